// `restock plan`'s job: the five task phases (section 3.3) for a target product, planned from the
// pose perception returns, timed to the controller's 50 Hz, written as trajectory.csv, a joint
// plot, a picture of the end-effector path and plan.json.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/planning/joint_planners.h"

namespace restock {

/// What `restock plan` parses.
struct PlanJobOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string target;
  std::string planner = "STOMP";
  std::string method = "fast";
  std::string out;
  int board = 1;
  std::optional<double> place_y;  // default: the target's place in `restock run`'s row
  std::string backend = "sim";
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;
};

/// Plans and writes the files into `out`. Without a plan (the target not recognised, no grasp or
/// no path), plan.json records the cause and RestockError is thrown, so a batch counts a failed
/// trial with its cause and the verb exits with the error.
void RunPlanJob(const PlanJobOptions& options);

}  // namespace restock
