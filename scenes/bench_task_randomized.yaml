# Task benchmark scenes with domain randomisation (restock bench task --scenario this file; the
# issue's ">= 90% with the scenario's domain randomisation on"): bench_task.yaml's scenes (E, F, I,
# K among B and G on the tray, 15 cm apart; the row beside the unmapped J and G on board 1), and
# each run draws from its seed what a real cell varies (docs/task.md, "Domain randomisation"; the
# ranges of domain_randomization_test.cpp): product masses and frictions as packaging and fill
# levels vary, contents settled off centre, the pads' wear, a noisier depth camera, the tray
# camera's mount a little off what calibration was told, the room's light, the arm's start and the
# stock's places along the board. The robot still plans with the catalog's values.
name: bench_task_randomized
seed: 1
object_set: 2
tray:
  products: [E, F, I, K, B, G]
  min_distance_m: 0.15
  margin_m: 0.04
  yaw_deg: random
  require_visible: true
shelf:
  - {board: 2, label: A, y: -0.30}
  - {board: 2, label: D, y: 0.05}
  - {board: 2, label: B, y: 0.32}
  - {board: 1, label: J, y: -0.2, unmapped: true}
  - {board: 1, label: H, y: 0.2}
  - {board: 1, label: G, y: -0.40, unmapped: true}
cameras:
  tray:
    position: [1.02, 0.0, 0.12]
    look_at: [0.44, 0.0, -0.15]
    width: 1280
    height: 720
    fovy_deg: 58
    mounting_error:
      translation_m: [0.015, -0.01, 0.01]
      rotation_deg: [1.0, -1.5, 0.5]
  workspace:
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
randomization:
  mass_scale: [0.8, 1.25]
  friction_scale: [0.7, 1.3]
  com_offset_m: 0.01
  pad_friction: [0.6, 1.0]
  depth_noise_scale: [1.0, 2.0]
  camera_translation_m: 0.005
  camera_rotation_deg: 0.5
  lighting: [0.5, 1.5]
  initial_joint_offset_deg: 5
  stock_offset_m: 0.02
