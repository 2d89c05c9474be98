# Test scene: arm at its zero pose (tool along +x, pads facing +-y, both horizontal); product I
# stands in a tray corner until a test moves it between the pads.
name: grasp
seed: 1
object_set: 2
tray:
  deck_size_m: [0.6, 1.0]   # the earlier 0.6 x 1.0 m deck this test's positions were chosen on
  deck_near_x_m: 0.22
  reach_check: false        # nothing is taken from it by a task run
  products: [{label: I, xy: [0.30, 0.40], yaw_deg: 0}]
  require_visible: false
proximity:
  max_range_m: 2.0
robot:
  initial_joints_deg: [0, 0, 0, 0, 0, 0, 0]
