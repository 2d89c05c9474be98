# Robustness case of Figure 13b / Table 5: an object outside the set (a food can from set 2) and
# two identical coke bottles.
name: robust_distractor
seed: 1
object_set: 1
tray:
  products: [basin, small_box, coke_bottle]
  duplicates: [{label: coke_bottle, count: 1}]
  distractors: [{set: 2, label: H}]
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
