# Robustness case of the paper's Figure 13a / Table 4: the basin partly hidden behind the coke bottle.
name: robust_occlusion
seed: 1
object_set: 1
tray:
  deck_size_m: [0.6, 1.0]   # the 0.6 x 1.0 m trolley deck of the recognition benchmarks
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: [basin, coke_bottle, spray_bottle, large_box]
  occlusion: {occluder: coke_bottle, target: basin}
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
