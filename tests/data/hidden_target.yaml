# Test scene: I stands behind F's broad side, as the tray camera sees them, so it cannot be
# recognised until F has been taken away (TaskRunTest.ATargetHiddenBehindAnotherIsTriedAgainAfterIt).
# The default scene's shelf and cameras.
name: hidden_target
seed: 7
object_set: 2
tray:
  products: [I, F]
  occlusion: {occluder: F, target: I}
  yaw_deg: 90
  require_visible: false
