// Time-optimal timing of a geometric joint path (ours, by hand: no Debian package has one; after
// TOPP-RA, Pham and Pham, "A New Approach to Time-Optimal Path Parameterization Based on
// Reachability Analysis", IEEE T-RO 34(3), 2018). The path keeps its shape; only its timing
// changes: as fast as the joints' speed and acceleration limits (and any further constraint, such
// as what a grasp can hold) allow at every point, from rest to rest. The quintic timings
// (quintic_interpolation.h) ride one fixed profile scaled until the worst point meets a limit; this
// one accelerates at the limit wherever a limit allows it.
#pragma once

#include <functional>
#include <vector>

#include "core/common/expected.h"
#include "core/planning/quintic_interpolation.h"

namespace restock {

/// A geometric path sampled at equal steps of its parameter s: the positions and their first two
/// derivatives by s, per grid point.
struct PathGrid {
  double step = 0;               // the parameter between neighbouring points
  std::vector<VecX> q, dq, ddq;  // at s_i = i * step, i = 0 .. n
  size_t size() const { return q.size(); }
};

/// The path that `trajectory` traces, parameterised by the trajectory's own time (so the
/// derivatives are exact and smooth, stops at knots included) and sampled at equal steps, none
/// longer than `max_step_rad` in joint space. A path of no length gives a grid of one point. Preconditions (checked, throws RestockError): a trajectory
/// with waypoints and a positive step.
PathGrid GridOfPath(const QuinticTrajectory& trajectory, double max_step_rad = 0.005);

/// A constraint at one grid point, linear in the path acceleration u = s'' and the squared path
/// speed x = s'^2: lower <= a u + b x <= upper. Rest (u = x = 0) must satisfy it (lower <= 0 <= upper).
struct PathConstraint {
  double a = 0, b = 0, lower = 0, upper = 0;
};

/// Appends grid point i's constraints beyond the joint limits (the held product's accelerations:
/// carry_timing.h).
using PathConstraintFn = std::function<void(const PathGrid& grid, size_t i, std::vector<PathConstraint>& out)>;

/// The joint limits at grid point i as PathConstraints: speed (dq_j^2 x <= v_j^2) and
/// acceleration (|dq_j u + ddq_j x| <= a_j).
void JointLimitConstraints(const PathGrid& grid, size_t i, const MotionLimits& limits, std::vector<PathConstraint>& out);

/// The fastest rest-to-rest path speeds on `grid` under the joint limits and `extra`: x per point
/// (x_0 = x_n = 0) and u per step (x_{i+1} = x_i + 2 step u_i). A backward pass finds the largest
/// speed at each point from which the end can still be reached at rest, a forward pass takes the
/// greatest acceleration that stays within it.
struct PathProfile {
  std::vector<double> x, u;
};
PathProfile TimeOptimalProfile(const PathGrid& grid, const MotionLimits& limits, const PathConstraintFn& extra = nullptr);

/// `geometry` (the trajectory `grid` was made from: GridOfPath; checked, throws RestockError)
/// timed as fast as the joint limits and `extra` allow: TimeOptimalProfile, then a piecewise
/// quintic with a knot every `knot_period_s` (the controller's period, so that its set points fall
/// on knots and a switch of the path acceleration spreads over one period rather than one grid
/// step): at each, the geometry's position where the profile is then, velocity dq s' and
/// acceleration dq s'' + ddq s'^2; at rest at both ends. A quintic cannot follow a switch within
/// its segment and passes the acceleration limit there, so the profile is found again under
/// limits shrunk by what the dense check sees (up to 4 rounds; then a uniform stretch). Errors
/// (kInternal) when the profile stalls between two points at rest inside the path.
Expected<QuinticTrajectory> TimeGrid(const QuinticTrajectory& geometry, const PathGrid& grid, const MotionLimits& limits,
                                     const PathConstraintFn& extra = nullptr, double knot_period_s = 0.02);

/// `geometry`'s path timed as fast as the joint limits and `extra` allow (GridOfPath, then
/// TimeGrid). Errors name the stage; the caller may keep `geometry`'s own timing.
Expected<QuinticTrajectory> TimeOptimalTrajectory(const QuinticTrajectory& geometry, const MotionLimits& limits,
                                                  const PathConstraintFn& extra = nullptr,
                                                  double max_step_rad = 0.005, double knot_period_s = 0.02);

}  // namespace restock
