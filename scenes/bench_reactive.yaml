# Reactive-motion trials (restock bench reactive; paper, section 5, Figures 22-23): E is taken from
# the tray and placed on board 1 close beside stock A, which the workspace camera's map leaves out
# (`unmapped`); each trial moves A and draws the gap and the entry's slant from its seed.
name: bench_reactive
seed: 1
object_set: 2
tray:
  products: [{label: E, xy: [0.36, 0.13], yaw_deg: -99}]
  require_visible: false
shelf:
  - {board: 1, label: A, y: 0.0, unmapped: true}
  - {board: 2, label: D, y: 0.05}
  - {board: 2, label: B, y: 0.32}
physics:
  timestep_s: 0.001
