# Recognition benchmark scenes for object set 2, as the paper's (Table 9): all eleven items A-K at
# random, partial occlusion allowed (up to half of a product's camera-facing side), the tray
# camera low and in front. The trolley deck is larger than the standard 0.6 x 1.0 m: 0.9 x 1.3 m,
# its robot-side edge where the standard one's is; even so eleven products 0.3 m apart fit in the
# camera's view on none of seeds 1-6, so they stand 0.25 m apart (0.3 m in the paper, 2.3.4).
# The easy scenes of earlier benchmarks (five products, none hidden, a raised camera):
# bench_set2_easy.yaml.
name: bench_set2
seed: 1
object_set: 2
tray:
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: random
  count: 11
  min_distance_m: 0.25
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
