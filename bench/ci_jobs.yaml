# The short regression batch CI runs against bench/baselines/ci.json (bench/ci_regression.sh):
# every tray product recognized on three seeds, and G, which is not on the tray (a find is a false
# positive), two plans, and the task for E and F on two seeds. Every outcome is committed in
# bench/baselines/ci_outcomes.json and compared exactly; F's turns depend on slipping control (with
# the static controller instead, s7 F slips and s8 F drops: measured 2026-12-18).
jobs:
  - {verb: recognize, scenario: ../scenes/default.yaml, seeds: '1:3', targets: [E, F, I, K, G], options: {method: fast}}
  - {verb: plan, scenario: ../scenes/default.yaml, seeds: '1:2', targets: [E, F]}
  - {verb: run, scenario: ../scenes/default.yaml, seeds: '7:8', targets: [E, F], options: {video-fps: 0}}
