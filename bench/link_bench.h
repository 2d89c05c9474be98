// `restock bench link`: the whole task over the remote link against added latency (docs/backend.md).
// Each seed runs in-process once, then over the links of a served cell (sim/cell/robot_server.h) on
// loopback, directly and through LinkProxy with each added latency and its jitter. The table gives
// task success per latency and how many targets ended as they did in-process.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/joint_planners.h"

namespace restock {

/// The benchmark's options, as `restock bench link` parses them.
struct LinkBenchOptions {
  std::string scenario;  // default: scenes/default.yaml
  std::string targets = "F";
  uint64_t seed = 1;  // the first seed
  int seeds = 20;
  std::vector<double> latencies_ms = {0, 10, 20, 50};  // added one-way; 0: the cell's link directly
  double jitter_ms = 5;  // uniform, on top of each non-zero latency
  double loss = 0;       // probability a message waits a 200 ms retransmission
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;
  std::string out;  // runs.jsonl, link.json and each link run's logs
};

/// Runs every seed in-process and over each latency, prints the table and writes what the options
/// ask for.
void RunLinkBench(LinkBenchOptions options);

}  // namespace restock
