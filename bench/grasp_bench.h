// `restock bench grasp`: the reactive grasp controller (paper, section 4) against its baselines on
// the same trials. Each trial grasps one product along a task planned from its true pose, lifts and
// carries it along the planned path, then holds it under seeded force and torque pulses
// (sim/trials/grasp_trials.h). Four controllers run every trial: slipping control (static + dynamic),
// the static part alone, a constant weight / (2 mu) and the gripper's maximum.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace restock {

/// The benchmark's options, as `restock bench grasp` parses them.
struct GraspBenchOptions {
  std::vector<std::string> products{"E", "F", "I", "K"};
  int trials = 10;    // per product
  uint64_t seed = 1;  // the first trial's; seeds without a feasible task are skipped
  int pulses = 3;     // disturbance pulses per trial
  std::string scenario;  // default: scenes/bench_grasp.yaml
  std::string json;      // the summary as one JSON object
  std::string out;       // runs.jsonl, store.sqlite and the pictures
};

/// Runs the trials, prints the table and writes what the options ask for.
void RunGraspBench(GraspBenchOptions options);

}  // namespace restock
