// Quintic interpolation of planned joint waypoints into fixed-rate set points (paper, section 3.3:
// the planned path is interpolated to the 50 Hz the controller takes). Each segment is a quintic
// polynomial; positions, velocities and accelerations are continuous everywhere, the trajectory
// starts and ends at rest, and it is time-scaled so no joint exceeds its speed or acceleration limit.
#pragma once

#include <vector>

#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// Per-joint limits for the time scaling (rad/s, rad/s^2 or m/s, m/s^2).
struct MotionLimits {
  VecX max_velocity;
  VecX max_acceleration;
};

/// The chain's speed limits (from the robot description) and accelerations that reach them in
/// `time_to_full_speed_s`. Errors name a joint without a speed limit.
Expected<MotionLimits> ChainMotionLimits(const SerialChain& chain, double time_to_full_speed_s);

/// A piecewise-quintic joint trajectory through waypoints at knot times.
struct QuinticTrajectory {
  std::vector<double> knot_times;  // (waypoints), from 0
  std::vector<VecX> waypoints;     // positions at the knots
  std::vector<VecX> velocities;    // at the knots (zero at both ends)
  std::vector<VecX> accelerations; // at the knots (zero at both ends)
  double duration() const { return knot_times.empty() ? 0 : knot_times.back(); }
};

/// Samples of a trajectory at a fixed period: q, qdot, qddot at t = k * period_s, the last at the
/// trajectory's end.
struct SampledTrajectory {
  double period_s = 0.02;
  std::vector<VecX> q, qd, qdd;
};

/// Fits the trajectory through `waypoints` (consecutive duplicates dropped) within `limits`.
/// Knot velocities follow the neighbouring segments' slopes (zero where the direction turns),
/// knot accelerations are zero, and the whole is slowed uniformly until every limit holds on a
/// dense check. Errors (kInvalidArgument) name the waypoint or joint: no waypoint, mixed sizes,
/// NaN, or a limit that is not positive.
Expected<QuinticTrajectory> FitQuintic(const std::vector<VecX>& waypoints, const MotionLimits& limits);

/// How a path's waypoints are timed.
enum class PathTiming {
  kPerSegment,  // FitQuintic
  kShorter,     // the shorter of FitQuintic and FitQuinticWholePath (see FitPath): dense straight
                // moves go as one move, free motions keep their local slowdowns
  kTimeOptimal, // kShorter's path, timed as fast as the limits allow (path_parameterization.h)
};

/// The same path timed as one move: the knots keep FitQuintic's tangents but ride a single
/// minimum-jerk profile from rest to rest over the whole path, scaled in time until the tightest
/// limit is just met. FitQuintic slows each segment that breaks a limit and then the whole by the
/// worst, so a dense straight move stops and starts through its knots (3 times slower on the
/// default scene's retreat); this one keeps speed through them, but a sharp turn in the middle
/// slows all of it (E's carry on the default scene: 8.0 s against 3.5 s). Errors as FitQuintic.
Expected<QuinticTrajectory> FitQuinticWholePath(const std::vector<VecX>& waypoints, const MotionLimits& limits);

/// The largest joint-space distance [rad] of the trajectory from the straight segments between its
/// waypoints (what the planners check), over a dense sampling of every segment.
double MaxChordDeviation(const QuinticTrajectory& trajectory);

/// How far from the checked path (the straight segments between the planner's waypoints) FitPath's
/// timings may go: the task planner's dense re-check step (10 mrad per joint, ours).
inline constexpr double kChordToleranceRad = 0.01;

/// The path timed by `timing`, within kChordToleranceRad of its straight segments: FitQuintic's
/// and FitQuinticWholePath's knot tangents can bulge a long segment far off its chord (0.08 rad
/// and more), so every segment that leaves it by more is halved along the chord and the path
/// fitted again. kShorter takes the shorter of the two timings; kTimeOptimal keeps kShorter's
/// path and retimes it (kShorter's own timing where that fails). Errors as FitQuintic, and
/// kInternal if ten halvings do not bring the motion onto the path.
Expected<QuinticTrajectory> FitPath(const std::vector<VecX>& waypoints, const MotionLimits& limits, PathTiming timing);

/// The largest ratio, over a dense check of every segment, of a joint's |velocity| to its limit and
/// of sqrt(|acceleration|) to the square root of its limit: the uniform slowdown that meets them all.
double LimitRatio(const QuinticTrajectory& trajectory, const MotionLimits& limits);
/// The same check's largest ratios of |velocity| and of |acceleration| to their limits, apart.
void LimitRatios(const QuinticTrajectory& trajectory, const MotionLimits& limits, double& velocity,
                 double& acceleration);

/// The same path slowed uniformly by `factor` (>= 1; checked, throws RestockError): knot times
/// times factor, velocities over it, accelerations over its square.
QuinticTrajectory Slowed(const QuinticTrajectory& trajectory, double factor);

/// Position, velocity and acceleration at time t (clamped to [0, duration]).
void Evaluate(const QuinticTrajectory& trajectory, double t, VecX& q, VecX& qd, VecX& qdd);

/// Samples at `period_s` (default 50 Hz); the duration is first stretched to a whole number of
/// periods (which only lowers speeds and accelerations) so the last sample is the last waypoint.
SampledTrajectory Sample(QuinticTrajectory trajectory, double period_s = 0.02);

/// Smoothness of a timed trajectory: the Euclidean norm of the joint jerk (rad/s^3), its time
/// average and its maximum over a dense sampling of every segment.
struct JerkStats {
  double mean = 0, max = 0;
};
JerkStats MeasureJerk(const QuinticTrajectory& trajectory);

}  // namespace restock
