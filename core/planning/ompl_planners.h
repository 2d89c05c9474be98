// The eleven OMPL planners of the paper's Figure 17a (BKPIECE, EST, KPIECE, LBKPIECE, PRM, PRM*,
// RRTConnect, RRT, RRT*, SBL, TRRT), on the same validity checker as STOMP, for comparison.
// OMPL stays in the source file.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// The planners by the names this project uses (as in issue 4: "PRMstar", "RRTstar", ...).
const std::vector<std::string>& OmplPlannerNames();

/// A joint-space problem: limits, endpoints and a state validity test.
struct OmplProblem {
  VecX start, goal, lower, upper;
  std::function<bool(const VecX&)> valid;
  double check_resolution = 0.005;  // motion checks every this fraction of the space's extent (ours)
};

struct OmplOptions {
  double time_limit_s = 1.0;  // anytime planners (PRM, PRM*, RRT*) use all of it
  bool simplify = true;       // OMPL's shortcutting and smoothing of the solution
};

/// Seeds OMPL's random generators; OMPL takes it once per process, before its first planner.
void SeedOmpl(uint64_t seed);

/// Plans with planner `name`. Errors: unknown name (listing the known), sizes or NaN, an invalid
/// start or goal (kInvalidArgument), no exact solution in time (kNotFound).
Expected<std::vector<VecX>> PlanOmpl(const std::string& name, const OmplProblem& problem,
                                     const OmplOptions& options = {});

}  // namespace restock
