// Measures of a joint-space path (waypoints joined by straight segments), shared by the planners,
// the task planner and the benchmark.
#pragma once

#include <functional>
#include <vector>

#include "core/kinematics/serial_chain.h"

namespace restock {

/// How many equal steps take a straight move from a to b with no joint moving more than
/// `step_rad` in one (at least 1): every dense check steps by it.
int StepsBetween(const VecX& a, const VecX& b, double step_rad);

/// Visits the path's first state, then states along each segment at steps of at most `step_rad`
/// per joint, up to and including its end; stops as soon as `visit` returns false. Returns
/// whether every state was visited (false for an empty path).
bool VisitAlong(const std::vector<VecX>& path, double step_rad, const std::function<bool(const VecX&)>& visit);

/// Densely re-checks a path: the lowest clearance at steps of at most `step_rad` per joint.
double MinClearanceAlong(const std::vector<VecX>& path, const std::function<double(const VecX&)>& clearance,
                         double step_rad);

/// Length of the path in joint space: the sum of its segments' Euclidean lengths (rad).
double JointPathLength(const std::vector<VecX>& path);

}  // namespace restock
