// `restock bench reactive`: the proximity layer (paper, section 3.4) on and off on the same
// placements beside stock the map does not contain (sim/trials/reactive_trials.h): how often the
// gripper or the product touches the stock or the shelf, how close it comes, and where the product
// ends up.
#pragma once

#include <cstdint>
#include <string>

namespace restock {

/// The benchmark's options, as `restock bench reactive` parses them.
struct ReactiveBenchOptions {
  int trials = 50;
  uint64_t seed = 1;     // the first trial's; seeds without a plan are skipped
  std::string scenario;  // default: scenes/bench_reactive.yaml
  std::string json;      // the summary as one JSON object
  std::string out;       // runs.jsonl, store.sqlite, distances.png and joints.png
};

/// Runs the trials with the layer off and on, prints the table and writes what the options ask for.
void RunReactiveBench(ReactiveBenchOptions options);

}  // namespace restock
