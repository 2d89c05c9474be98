# Object set 1 (paper, Figure 2a): seven objects of different size and shape on the tray.
# Seven products of this size do not fit 0.3 m apart on our 0.6 x 1.0 m tray (the basin alone is
# 0.32 m across), so this scene spaces them 0.25 m and places them on the whole tray: some may be
# partly out of the tray camera's view.
name: set1
seed: 11
object_set: 1
tray:
  deck_size_m: [0.6, 1.0]   # the 0.6 x 1.0 m trolley deck of the recognition benchmarks
  deck_near_x_m: 0.22       # the recognition deck, 8 cm further in than the task cell's (docs/world.md)
  reach_check: false        # recognition only: nothing is taken from this deck
  products: [basin, small_box, coke_bottle, handle_bottle, spray_bottle, large_box, glass]
  min_distance_m: 0.25
  yaw_deg: random
  require_visible: false
