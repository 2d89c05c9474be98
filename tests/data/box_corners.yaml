# Test scene: box G alone at a known pose, seen obliquely by a noise-free tray camera.
name: box_corners
seed: 1
object_set: 2
tray:
  products: [{label: G, xy: [0.55, 0.0], yaw_deg: 30}]
  require_visible: false
cameras:
  tray:
    position: [0.85, 0.22, 0.12]
    look_at: [0.55, 0.0, -0.10]
    width: 1280
    height: 720
    fovy_deg: 58
    noise: {enabled: false}
