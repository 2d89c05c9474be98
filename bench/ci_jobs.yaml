# The short regression batch CI runs against bench/baselines/ci.json (bench/ci_regression.sh):
# every tray product recognized on six seeds, and G, which is not on the tray (a find is a false
# positive), two plans, and one whole turn of the task.
jobs:
  - {verb: recognize, scenario: ../scenes/default.yaml, seeds: '1:6', targets: [E, F, I, K, G], options: {method: fast}}
  - {verb: plan, scenario: ../scenes/default.yaml, seeds: '1:2', targets: [E, F]}
  - {verb: run, scenario: ../scenes/default.yaml, seed: 7, targets: [E], options: {video-fps: 0}}
