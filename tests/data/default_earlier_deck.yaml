# Test scene: the default scene as it stood on the earlier 0.6 x 1.0 m deck (x from 0.22 m), five
# products 0.3 m apart: the capture on which the recorded-cloud path was checked against the
# simulated one (docs/perception.md, Recorded clouds). Nothing is taken from it.
name: default_earlier_deck
seed: 7
object_set: 2
tray:
  products: [E, F, I, K, C]
  min_distance_m: 0.30   # paper, section 2.3.4
  deck_size_m: [0.6, 1.0]
  deck_near_x_m: 0.22
  reach_check: false
  margin_m: 0.02
  yaw_deg: random
  require_visible: true  # every tray product wholly inside the tray camera's image
shelf:                   # products already on the boards (board 0 is the lowest)
  - {board: 2, label: A, y: -0.30}
  - {board: 2, label: D, y: 0.05}
  - {board: 2, label: B, y: 0.32}
  - {board: 1, label: J, y: -0.2}
  - {board: 1, label: H, y: 0.2}
cameras:
  tray:                  # RealSense D4xx-like, depth only (section 2.1 and 2.3.4)
    position: [1.02, 0.0, 0.12]
    look_at: [0.44, 0.0, -0.15]
    width: 1280
    height: 720
    fovy_deg: 58
    mounting_error:      # what the robot is told is this far off: calibration (section 2.1) finds it
      translation_m: [0.015, -0.01, 0.01]
      rotation_deg: [1.0, -1.5, 0.5]
  workspace:             # Kinect-like, for the collision map (section 3.1)
    position: [0.70, -1.90, 1.25]
    look_at: [0.05, 0.0, 0.05]
    width: 640
    height: 480
    fovy_deg: 43
proximity:
  max_range_m: 0.30
  noise_std_m: 0.0
physics:
  timestep_s: 0.001
