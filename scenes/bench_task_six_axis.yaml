# scenes/bench_task.yaml with the generic six-axis arm (scenes/robot/six_axis.yaml) in place of the SIA5F:
# the same tray, shelf and seeds, for the task benchmark on a second arm (docs/benchmarks.md).
# Task benchmark scenes (restock bench task; paper, section 5 and Table 10): the four targets E, F,
# I and K among two other set-2 products (B, G) at random poses 15 cm apart, so that from the tray
# camera in front (as in the paper's Figure 5) products may partly hide each other; the shelf
# stocked as in the default scene, with one more product on the target board; the targets fill the
# row beside J, which the workspace camera's map leaves out (unmapped), as does G: the first
# placement goes 2 cm beside stock the planner cannot see, so it needs the proximity layer. The
# seed draws the tray; every target goes to board 1.
name: bench_task_six_axis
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
robot:
  description: robot/six_axis.yaml
