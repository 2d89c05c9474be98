#include "core/planning/path_parameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace restock {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Samples per knot segment of the input when finding its fastest joint-space speed (ours).
constexpr int kLengthSamples = 64;
// Bisection steps for the largest controllable speed at a point (ours: 2^-50 of the bound).
constexpr int kBisections = 50;
// |a| below this makes a constraint one on x alone (ours).
constexpr double kTinyCoefficient = 1e-12;
// The bisection's upper end where no speed bound applies [(rad/s)^2 per rad^2] (ours).
constexpr double kLargestSquaredSpeed = 1e6;
// Rounds of shrinking the limits the profile is found under, where the quintics between grid
// points pass a limit (ours; two are usually enough).
constexpr int kShrinkRounds = 4;
// The share of the velocity limits the profile may use: a profile riding a limit exactly passes
// it by rounding between grid points (ours).
constexpr double kVelocityMargin = 0.999;

// The interval of u that grid point i's constraints allow at squared speed x (empty: lo > hi).
struct Interval {
  double lo = -kInf, hi = kInf;
  bool empty() const { return lo > hi; }
};

// Narrows `u` to where lower <= a u + rest <= upper; false when no u (or x alone) can.
bool Narrow(double a, double rest, double lower, double upper, Interval& u) {
  const double lo = lower - rest, hi = upper - rest;
  if (std::fabs(a) < kTinyCoefficient) return lo <= 0 && hi >= 0;
  const double u0 = lo / a, u1 = hi / a;
  u.lo = std::max(u.lo, std::min(u0, u1));
  u.hi = std::min(u.hi, std::max(u0, u1));
  return true;
}

// The path accelerations u of the step from a point at squared speed x to the next, which keep
// both ends' constraints: here at (u, x), there at (u, x + 2 h u) (TOPP-RA's collocation, which
// sees a limit the next point brings before the step is taken).
Interval StepAcceleration(const std::vector<PathConstraint>& here, const std::vector<PathConstraint>& there, double x,
                          double h) {
  Interval u;
  for (const PathConstraint& c : here)
    if (!Narrow(c.a, c.b * x, c.lower, c.upper, u)) return {1, 0};
  for (const PathConstraint& c : there)
    if (!Narrow(c.a + 2 * h * c.b, c.b * x, c.lower, c.upper, u)) return {1, 0};
  return u;
}

// The largest x at which a constraint with a = 0 still holds (the speed bounds).
double SpeedBound(const std::vector<PathConstraint>& constraints) {
  double bound = kInf;
  for (const PathConstraint& c : constraints)
    if (std::fabs(c.a) < kTinyCoefficient && c.b > 0) bound = std::min(bound, c.upper / c.b);
  return bound;
}

// The step accelerations from squared speed x that keep the constraints and land the next point
// in [0, next_hi] (empty: none).
Interval ControllableStep(const std::vector<PathConstraint>& here, const std::vector<PathConstraint>& there, double x,
                          double h, double next_hi) {
  Interval u = StepAcceleration(here, there, x, h);
  u.lo = std::max(u.lo, -x / (2 * h));
  u.hi = std::min(u.hi, (next_hi - x) / (2 * h));
  return u;
}

}  // namespace

PathGrid GridOfPath(const QuinticTrajectory& trajectory, double max_step_rad) {
  if (trajectory.waypoints.empty()) ThrowInvalid("path grid: the trajectory has no waypoint");
  if (!(max_step_rad > 0)) ThrowInvalid("path grid: step " + std::to_string(max_step_rad) + " rad is not positive");
  // The path's parameter is the trajectory's own time: its derivatives are then exact and smooth
  // (an arc-length resampling has corners wherever the input stops at a knot).
  VecX q, qd, qdd;
  double fastest = 0;
  for (size_t k = 0; k + 1 < trajectory.knot_times.size(); ++k) {
    const double t0 = trajectory.knot_times[k], T = trajectory.knot_times[k + 1] - t0;
    for (int i = 0; i <= kLengthSamples; ++i) {
      Evaluate(trajectory, t0 + T * i / kLengthSamples, q, qd, qdd);
      fastest = std::max(fastest, qd.norm());
    }
  }
  PathGrid grid;
  const double duration = trajectory.duration();
  if (!(duration * fastest > 1e-9)) {
    grid.q = {trajectory.waypoints.back()};
    grid.dq = grid.ddq = {VecX::Zero(grid.q[0].size())};
    return grid;
  }
  // Equal steps of the parameter, none longer than max_step_rad in joint space.
  const int n = static_cast<int>(std::ceil(duration * fastest / max_step_rad));
  grid.step = duration / n;
  for (int i = 0; i <= n; ++i) {
    Evaluate(trajectory, std::min(duration, i * grid.step), q, qd, qdd);
    grid.q.push_back(q), grid.dq.push_back(qd), grid.ddq.push_back(qdd);
  }
  return grid;
}

void JointLimitConstraints(const PathGrid& grid, size_t i, const MotionLimits& limits, std::vector<PathConstraint>& out) {
  for (Eigen::Index j = 0; j < grid.dq[i].size(); ++j) {
    const double d = grid.dq[i][j], dd = grid.ddq[i][j];
    const double v = limits.max_velocity[j], a = limits.max_acceleration[j];
    out.push_back({0, d * d, -kInf, v * v});
    out.push_back({d, dd, -a, a});
  }
}

PathProfile TimeOptimalProfile(const PathGrid& grid, const MotionLimits& limits, const PathConstraintFn& extra) {
  const size_t n = grid.size();
  PathProfile profile;
  profile.x.assign(n, 0.0);
  profile.u.assign(n > 0 ? n - 1 : 0, 0.0);
  if (n < 2) return profile;
  const double h = grid.step;
  std::vector<std::vector<PathConstraint>> constraints(n);
  for (size_t i = 0; i < n; ++i) {
    JointLimitConstraints(grid, i, limits, constraints[i]);
    if (extra) extra(grid, i, constraints[i]);
  }
  // Backward: the largest squared speed at each point from which the end is reached at rest
  // (the set is an interval from 0: rest is always allowed, and it is convex).
  std::vector<double> hi(n, 0.0);
  for (size_t i = n - 1; i-- > 0;) {
    const auto controllable = [&](double x) {
      return !ControllableStep(constraints[i], constraints[i + 1], x, h, hi[i + 1]).empty();
    };
    double lo = 0, up = std::min(SpeedBound(constraints[i]), kLargestSquaredSpeed);
    if (controllable(up)) {
      hi[i] = up;
      continue;
    }
    for (int k = 0; k < kBisections; ++k) {
      const double mid = 0.5 * (lo + up);
      (controllable(mid) ? lo : up) = mid;
    }
    hi[i] = lo;
  }
  // Forward: from rest, the greatest acceleration that keeps the next point controllable.
  for (size_t i = 0; i + 1 < n; ++i) {
    const double x = std::min(profile.x[i], hi[i]);
    profile.x[i] = x;
    const Interval u = ControllableStep(constraints[i], constraints[i + 1], x, h, hi[i + 1]);
    // (empty only by rounding at the bisection's edge)
    profile.x[i + 1] = std::clamp(x + 2 * h * std::max(u.lo, u.hi), 0.0, hi[i + 1]);
    profile.u[i] = (profile.x[i + 1] - x) / (2 * h);
  }
  profile.x[n - 1] = 0;
  return profile;
}

namespace {

// The profile as a piecewise quintic with a knot about every knot_period_s: at each knot the
// geometry's position where the profile then is, the velocity dq s' and the mean acceleration over
// the period about the knot.
Expected<QuinticTrajectory> QuinticOfProfile(const QuinticTrajectory& geometry, const PathGrid& grid,
                                             const PathProfile& profile, double knot_period_s) {
  const size_t n = grid.size();
  std::vector<double> time(n, 0.0);  // when the profile reaches grid point i
  for (size_t i = 1; i < n; ++i) {
    const double speeds = std::sqrt(profile.x[i - 1]) + std::sqrt(profile.x[i]);
    if (!(speeds > 1e-9))
      return MakeError(ErrorCode::kInternal, "time-optimal timing: the path stalls at rest between grid points " +
                                                 std::to_string(i - 1) + " and " + std::to_string(i) + " of " +
                                                 std::to_string(n));
    time[i] = time[i - 1] + 2 * grid.step / speeds;
  }
  const double duration = time.back();
  // The last period between half and one and a half of the others (a sliver would ask the quintic
  // for more than the limits over nothing).
  const int knots = std::max(1, static_cast<int>(std::lround(duration / knot_period_s)));
  // The path parameter and its rate at time tau (constant u within a grid step).
  struct At {
    double s, speed;
  };
  const auto at = [&](double tau) {
    tau = std::clamp(tau, 0.0, duration);
    const size_t i = std::min<size_t>(std::upper_bound(time.begin(), time.end(), tau) - time.begin(), n - 1) - 1;
    const double dt = tau - time[i], u = profile.u[i], v0 = std::sqrt(profile.x[i]);
    return At{std::min(i * grid.step + v0 * dt + 0.5 * u * dt * dt, geometry.duration()), v0 + u * dt};
  };
  QuinticTrajectory t;
  VecX q, dq, ddq, dq_before, dq_after;
  for (int k = 0; k <= knots; ++k) {
    const double tk = k == knots ? duration : k * knot_period_s;
    const At here = at(tk);
    Evaluate(geometry, here.s, q, dq, ddq);
    const bool end = k == 0 || k == knots;
    t.knot_times.push_back(tk);
    t.waypoints.push_back(k == knots ? geometry.waypoints.back() : q);
    t.velocities.push_back(end ? VecX(VecX::Zero(q.size())) : VecX(dq * here.speed));
    // The mean acceleration over the period about the knot (its half inside the path at the
    // ends), so that a switch within it is shared out rather than met by the quintic alone.
    const double span = (k == 0 || k == knots ? 0.5 : 1.0) * knot_period_s;
    const At before = at(k == 0 ? tk : tk - 0.5 * knot_period_s), after = at(k == knots ? tk : tk + 0.5 * knot_period_s);
    Evaluate(geometry, before.s, q, dq_before, ddq);
    Evaluate(geometry, after.s, q, dq_after, ddq);
    t.accelerations.push_back((dq_after * after.speed - dq_before * before.speed) / span);
  }
  return t;
}

}  // namespace

Expected<QuinticTrajectory> TimeGrid(const QuinticTrajectory& geometry, const PathGrid& grid, const MotionLimits& limits,
                                     const PathConstraintFn& extra, double knot_period_s) {
  if (!(knot_period_s > 0)) ThrowInvalid("time-optimal timing: knot period " + std::to_string(knot_period_s) + " s is not positive");
  if (grid.size() < 2 || std::fabs(grid.step * (grid.size() - 1) - geometry.duration()) > 1e-9 * (1 + geometry.duration()))
    ThrowInvalid("time-optimal timing: the grid is not one of the geometry's (GridOfPath)");
  // The profile meets the limits at the grid points; between them, where the path acceleration
  // switches (at a limit on either side), a quintic cannot jump and overshoots. Such overshoots
  // scale with the accelerations, so the limits the profile is found under shrink by the ratio
  // the dense check sees (velocity by it, acceleration by its square), round by round.
  MotionLimits inner = limits;
  inner.max_velocity *= kVelocityMargin;
  for (int round = 0;; ++round) {
    auto t = QuinticOfProfile(geometry, grid, TimeOptimalProfile(grid, inner, extra), knot_period_s);
    if (!t.ok()) return t;
    double velocity = 0, acceleration = 0;
    LimitRatios(t.value(), limits, velocity, acceleration);
    const double worst = std::max(velocity, std::sqrt(acceleration));
    if (worst <= 1) return t;
    if (round == kShrinkRounds) return Slowed(t.value(), worst * 1.001);
    if (velocity > 1) inner.max_velocity /= velocity * 1.001;
    if (acceleration > 1) inner.max_acceleration /= acceleration * 1.001;
  }
}

Expected<QuinticTrajectory> TimeOptimalTrajectory(const QuinticTrajectory& geometry, const MotionLimits& limits,
                                                  const PathConstraintFn& extra, double max_step_rad,
                                                  double knot_period_s) {
  if (geometry.waypoints.empty()) return MakeError(ErrorCode::kInvalidArgument, "time-optimal timing: no waypoint");
  if (limits.max_velocity.size() != geometry.waypoints[0].size() ||
      limits.max_acceleration.size() != geometry.waypoints[0].size())
    return MakeError(ErrorCode::kInvalidArgument, "time-optimal timing: limits for " +
                                                      std::to_string(limits.max_velocity.size()) + " joints, path has " +
                                                      std::to_string(geometry.waypoints[0].size()));
  const PathGrid grid = GridOfPath(geometry, max_step_rad);
  if (grid.size() < 2) return geometry;  // a path of no length: nothing to time
  return TimeGrid(geometry, grid, limits, extra, knot_period_s);
}

}  // namespace restock
