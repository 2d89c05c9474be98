# Robustness case of the paper's Figure 13a / Table 4: the basin partly hidden behind the coke bottle.
name: robust_occlusion
seed: 1
object_set: 1
tray:
  products: [basin, coke_bottle, spray_bottle, large_box]
  occlusion: {occluder: coke_bottle, target: basin}
  min_distance_m: 0.25
cameras:
  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}
