# Recognition benchmark scenes for object set 1, as the paper's (Tables 1-3): all seven objects at
# random 0.3 m apart (section 2.3.4), partial occlusion allowed (up to half of a product's
# camera-facing side), the tray camera low and in front. Seven products 0.3 m apart do not fit in
# the low camera's view of the standard 0.6 x 1.0 m deck, so the trolley deck is larger:
# 0.9 x 1.3 m, its robot-side edge where the standard one's is. The easy scenes of earlier
# benchmarks (five products, none hidden, a raised camera): bench_set1_easy.yaml.
name: bench_set1
seed: 1
object_set: 1
tray:
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: random
  count: 7
  min_distance_m: 0.30
  yaw_deg: random
  max_hidden_fraction: 0.5
  deck_size_m: [0.9, 1.3]
cameras:
  tray:                  # the default tray camera's height and tilt, 0.2 m beyond the larger deck
    position: [1.32, 0.0, 0.12]
    look_at: [0.6, 0.0, -0.15]
    mounting_error:      # the installer's pose is off; the benchmark calibrates first (section 2.1)
      translation_m: [0.015, -0.01, 0.01]
      rotation_deg: [1.0, -1.5, 0.5]
