# Test scene: board 1 stocked from side to side, so no target has a place on it: no tray draw can
# pass the reach check (sim/task/scene_draw.h), whatever the seed.
name: full_shelf
seed: 3
object_set: 2
tray:
  products: [K]
  require_visible: false
shelf:                 # 10 cm apart: 4 cm gaps, where K needs 9 cm (its 5 cm and 2 cm each side)
  - {board: 1, label: A, y: -0.45}
  - {board: 1, label: A, y: -0.35}
  - {board: 1, label: A, y: -0.25}
  - {board: 1, label: A, y: -0.15}
  - {board: 1, label: A, y: -0.05}
  - {board: 1, label: A, y: 0.05}
  - {board: 1, label: A, y: 0.15}
  - {board: 1, label: A, y: 0.25}
  - {board: 1, label: A, y: 0.35}
  - {board: 1, label: A, y: 0.45}
