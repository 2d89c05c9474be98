# Grasp-control trials (restock bench grasp; paper, section 4): one product alone on the tray, at a
# random pose drawn from the seed; the benchmark replaces the listed product with each of its own.
# The shelf is stocked as in the default scene; no cameras are needed (trials plan from true poses).
name: bench_grasp
seed: 1
object_set: 2
tray:
  products: [E]
  margin_m: 0.05         # away from the rim, so every approach direction stays open (F, 0.17 m long, fits the 0.32 m deep deck)
  yaw_deg: random
  require_visible: false
shelf:
  - {board: 2, label: A, y: -0.30}
  - {board: 2, label: D, y: 0.05}
  - {board: 1, label: J, y: -0.2}
  - {board: 1, label: H, y: 0.2}
physics:
  timestep_s: 0.001
