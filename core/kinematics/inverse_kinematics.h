// Constrained inverse kinematics in the manner of Trac-IK (Beeson and Ames 2015), which the paper
// uses (section 3): a Newton solver with random restarts and an SQP solver (NLopt's SLSQP) take
// turns on the same goal, and the paper's virtual joint limits (section 5) keep targets from
// causing reconfigurations. Attempts are budgeted by count (so a seed gives one answer on any
// machine) and, optionally, by wall time as Trac-IK does (5 ms is its default); restarts draw from
// a seeded stream.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// What a solution is chosen for once one is found (Trac-IK's solve types).
enum class IkSolveType {
  kSpeed,         // the first solution
  kDistance,      // the solution closest to the seed among those found within the budget
  kManipulation,  // the solution of highest manipulability sqrt(det(J J^T))
};

struct IkOptions {
  IkSolveType type = IkSolveType::kSpeed;
  double position_tolerance_m = 1e-5;    // Trac-IK's default eps
  double rotation_tolerance_rad = 1e-5;
  int max_attempts = 200;                // Newton and SQP attempts together (ours)
  int iterations_per_attempt = 100;      // Newton steps or SQP evaluations per attempt (ours)
  int extra_attempts = 12;               // kDistance / kManipulation: attempts after the first hit
  // Wall-time budget [s], checked after every attempt (0: none). With it the answer depends on the
  // machine's speed, as Trac-IK's does; without it only on the seed.
  double max_time_s = 0;
  uint64_t seed = 1;
};

struct IkSolution {
  VecX q;
  double position_error_m = 0;
  double rotation_error_rad = 0;
  int attempts = 0;      // attempts used
  std::string solver;    // "newton" or "sqp": which found the returned solution
};

/// Joint positions that put frame `frame` at X_BF_target, starting from q_seed (which must lie
/// within the limits, clamped otherwise). Errors: bad sizes or NaN (kInvalidArgument), and no
/// solution within the budget (kNotFound, with the best error reached).
Expected<IkSolution> SolveIk(const SerialChain& chain, int frame, const Pose& X_BF_target, const VecX& q_seed,
                             const IkOptions& options = {});

/// The paper's virtual joint limits (section 5): each named joint keeps only the half of its range
/// on the side of zero where q_current has it ([0, upper] when q_current >= 0, else [lower, 0]),
/// so that no target can make the arm flip through that joint's zero. Unknown names are an error.
Expected<SerialChain> WithVirtualLimits(const SerialChain& chain, const VecX& q_current,
                                        const std::vector<std::string>& joints);

/// Manipulability sqrt(det(J J^T)) of a frame at q (Yoshikawa).
double Manipulability(const SerialChain& chain, const VecX& q, int frame);

}  // namespace restock
