# Robustness case of Figure 13c / Table 6: partial occlusion, an object outside the set and two
# identical products together.
name: robust_all
seed: 1
object_set: 1
tray:
  products: [basin, coke_bottle]
  duplicates: [{label: coke_bottle, count: 1}]
  distractors: [{set: 2, label: H}]
  occlusion: {occluder: "coke_bottle#2", target: basin}
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
