// `restock bench planning`: the paper's Figure 17a for our world. The five motion problems of
// bench/planning_problems.h, drawn anew in every trial, each solved by STOMP and the eleven OMPL
// planners on the same collision world (fixtures and the workspace camera's OctoMap), every answer
// re-checked densely by the same judge.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/path_validity.h"

namespace restock {

/// The benchmark's options, as `restock bench planning` parses them.
struct PlanningBenchOptions {
  int trials = 50;    // as the paper
  uint64_t seed = 1;  // the first scene's; seeds without a feasible task are skipped
  std::string scenario;               // default: scenes/default.yaml
  std::vector<std::string> planners;  // default: all
  std::vector<double> budgets_s = {0.1, 0.25, 0.5, 1, 2, 5};  // each run gets the largest
  double margin_m = PathValidity{}.margin_m;
  bool starting_paths = true;
  std::string json;  // the summary as one JSON object
  std::string out;   // runs.jsonl, store.sqlite, the charts and ompl_benchmark.log
};

/// Solves every trial's problems with every planner, prints the tables and writes what the options
/// ask for.
void RunPlanningBench(PlanningBenchOptions options);

}  // namespace restock
