# Test scene: the tray camera 0.5 m straight above the empty part of the tray deck, noise off.
name: depth_plane
seed: 1
object_set: 2
tray:
  deck_size_m: [0.6, 1.0]   # the earlier 0.6 x 1.0 m deck this test's positions were chosen on
  deck_near_x_m: 0.22
  reach_check: false        # nothing is taken from it by a task run
  products: [{label: G, xy: [0.30, 0.40], yaw_deg: 0}]
  require_visible: false
cameras:
  tray:
    position: [0.52, -0.20, 0.35]
    look_at: [0.52, -0.20, -0.15]
    width: 640
    height: 480
    fovy_deg: 40
    noise: {enabled: false}
robot:
  initial_joints_deg: [90, 0, 0, 0, 0, 0, 0]  # arm swung aside, out of the camera's view
