# Test scene: the default scene's shelf, with I (where the default has H) on board 1 left out of the
# workspace camera's map. Not H: its tinplate returns too little light at 2 m for the camera to map
# it even when mapped (docs/world.md, material holes), and this scene tests the flag, not the camera.
name: unmapped_stock
seed: 7
object_set: 2
tray:
  products: [E, F]
  require_visible: false
shelf:
  - {board: 2, label: A, y: -0.30}
  - {board: 1, label: J, y: -0.2}
  - {board: 1, label: I, y: 0.2, unmapped: true}
cameras:
  workspace:
    position: [0.70, -1.90, 1.25]
    look_at: [0.05, 0.0, 0.05]
    width: 640
    height: 480
    fovy_deg: 43
