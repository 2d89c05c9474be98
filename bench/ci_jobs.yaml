# The short regression batch CI runs against bench/baselines/ci.json (bench/ci_regression.sh):
# every tray product recognized on two seeds, and G, which is not on the tray (a find is a false
# positive), two plans, and the whole task (E, F, I, K) on two seeds. The seeds are ones whose tray draw
# the reach check passes at once or nearly (sim/task/scene_draw.h; every job resolves it, and a
# rejected draw costs seconds), so the batch stays short. Every outcome is committed in
# bench/baselines/ci_outcomes.json and compared exactly; F's turns depend on slipping control (with
# the static controller instead, s7 F slips and s8 F drops: measured 2026-12-18).
jobs:
  - {verb: recognize, scenario: ../scenes/default.yaml, seeds: '11:12', targets: [E, F, I, K, G], options: {method: fast}}
  - {verb: plan, scenario: ../scenes/default.yaml, seeds: '11:12', targets: [E, F]}
  - {verb: run, scenario: ../scenes/default.yaml, seeds: '7:8', targets: [E, F, I, K], options: {video-fps: 0}}
