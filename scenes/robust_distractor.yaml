# Robustness case of Figure 13b / Table 5: an object outside the set (a food can from set 2) and
# two identical coke bottles.
name: robust_distractor
seed: 1
object_set: 1
tray:
  deck_size_m: [0.6, 1.0]   # the 0.6 x 1.0 m trolley deck of the recognition benchmarks
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: [basin, small_box, coke_bottle]
  duplicates: [{label: coke_bottle, count: 1}]
  distractors: [{set: 2, label: H}]
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
