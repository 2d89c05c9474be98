// The eleven OMPL planners of the paper's Figure 17a (BKPIECE, EST, KPIECE, LBKPIECE, PRM, PRM*,
// RRTConnect, RRT, RRT*, SBL, TRRT), on the same validity checker as STOMP, for comparison.
// OMPL stays in the source file.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// The planners by the names this project uses (as in issue 4: "PRMstar", "RRTstar", ...).
const std::vector<std::string>& OmplPlannerNames();

/// A joint-space problem: limits, endpoints and a state validity test.
struct OmplProblem {
  VecX start, goal, lower, upper;
  std::function<bool(const VecX&)> valid;
  double step_rad = 0.005;  // motions are checked at steps of at most this per joint (the judge's
                            // resolution, PathValidity::step_rad; not OMPL's fraction of the extent)
};

struct OmplOptions {
  double time_limit_s = 1.0;            // wall time for planning
  bool stop_at_first_solution = false;  // anytime planners (PRM, PRM*, RRT*) otherwise use all of it
};

/// A solution and how it came about.
struct OmplResult {
  std::vector<VecX> path;
  double solved_s = 0;  // when the path was found
};

/// Seeds OMPL's random generators; OMPL takes it once per process, before its first planner.
void SeedOmpl(uint64_t seed);

/// Plans with planner `name` within options.time_limit_s; every motion is checked at
/// problem.step_rad and no state after the time is up, so the call overruns its budget by at
/// most one state check. Errors: unknown name (listing the
/// known), sizes, NaN or a non-positive time or step, an invalid start or goal
/// (kInvalidArgument), no exact solution in time (kNotFound).
Expected<OmplResult> PlanOmpl(const std::string& name, const OmplProblem& problem, const OmplOptions& options = {});

}  // namespace restock
