# The easy recognition scenes for object set 2 (the first benchmark's; scenes/bench_set2.yaml is the paper-like one): five of the eleven items A-K,
# drawn at random with the seed, 0.3 m apart and wholly in the tray camera's view.
name: bench_set2_easy
seed: 1
object_set: 2
tray:
  deck_size_m: [0.6, 1.0]   # the 0.6 x 1.0 m trolley deck of the recognition benchmarks
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: random
  count: 5
  min_distance_m: 0.30
  yaw_deg: random
cameras:
  tray:                  # as set 1's: high enough that no product hides another (require_visible)
    position: [1.05, 0.0, 0.30]
    look_at: [0.45, 0.0, -0.15]
    noise: {model: simple}  # the white axial model these scenes were measured with
    mounting_error:      # the installer's pose is off; the benchmark calibrates first (section 2.1)
      translation_m: [0.015, -0.01, 0.01]
      rotation_deg: [1.0, -1.5, 0.5]
