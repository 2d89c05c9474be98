# Robustness case of Figure 13c / Table 6: partial occlusion, an object outside the set and two
# identical products together.
name: robust_all
seed: 1
object_set: 1
tray:
  deck_size_m: [0.6, 1.0]   # the 0.6 x 1.0 m trolley deck of the recognition benchmarks
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: [basin, coke_bottle]
  duplicates: [{label: coke_bottle, count: 1}]
  distractors: [{set: 2, label: H}]
  occlusion: {occluder: "coke_bottle#2", target: basin}
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
