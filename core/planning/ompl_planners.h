// The eleven OMPL planners of the paper's Figure 17a (BKPIECE, EST, KPIECE, LBKPIECE, PRM, PRM*,
// RRTConnect, RRT, RRT*, SBL, TRRT), on the same validity checker as STOMP, for comparison.
// OMPL stays in the source file.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/budget.h"
#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// The planners by the names this project uses ("PRMstar", "RRTstar", ...).
const std::vector<std::string>& OmplPlannerNames();

/// A joint-space problem: limits, endpoints and a state validity test.
struct OmplProblem {
  VecX start, goal, lower, upper;
  std::function<bool(const VecX&)> valid;
  double step_rad = 0.005;  // motions are checked at steps of at most this per joint (the judge's
                            // resolution, PathValidity::step_rad; not OMPL's fraction of the extent)
};

struct OmplOptions {
  Budget budget = Budget::Queries(20000);  // each state validity check spends one query; it must
                                           // have a limit (its wall clock runs from its making)
  bool stop_at_first_solution = false;  // anytime planners (PRM, PRM*, RRT*) otherwise use all of it
  uint64_t seed = 1;                    // OMPL's streams for this call (SeedOmpl), whatever ran before
};

/// A solution and how it came about.
struct OmplResult {
  std::vector<VecX> path;
  double solved_s = 0;  // when the path was found
};

/// The OMPL this binary is built against, "MAJOR.MINOR.PATCH" (Debian's OMPL_VERSION is empty).
std::string OmplVersion();

/// Seeds OMPL's process-wide generator of its generators' seeds: the planners and samplers made
/// after it draw the same streams whatever ran before. PlanOmpl calls it with options.seed.
void SeedOmpl(uint64_t seed);

/// Plans with planner `name` within options.budget, its random streams seeded by options.seed
/// (OMPL's seeds are process-wide: calls must not run concurrently); every motion is checked at problem.step_rad
/// and no state once the budget is used up, so the call overruns it by at most one state check.
/// Errors: unknown name (listing the known), sizes, NaN, an unlimited budget or a non-positive
/// step, an invalid start or goal (kInvalidArgument), no exact solution within the budget
/// (kNotFound).
Expected<OmplResult> PlanOmpl(const std::string& name, const OmplProblem& problem, const OmplOptions& options = {});

}  // namespace restock
