#include "core/planning/quintic_interpolation.h"

#include <algorithm>
#include <cmath>

#include "core/planning/path_parameterization.h"

namespace restock {
namespace {

// Samples per segment for the dense limit check (ours).
constexpr int kCheckSamples = 64;
// Rounds of per-segment stretching before the uniform stretch that guarantees the limits (ours).
constexpr int kStretchRounds = 30;

// Coefficients of x(s) = sum c_k s^k on s in [0, T] from position, velocity and acceleration at
// both ends.
struct Quintic {
  double c[6];
  Quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T) {
    const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    c[0] = x0;
    c[1] = v0;
    c[2] = a0 / 2;
    c[3] = (20 * (x1 - x0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
    c[4] = (30 * (x0 - x1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
    c[5] = (12 * (x1 - x0) - (6 * v1 + 6 * v0) * T - (a0 - a1) * T2) / (2 * T5);
  }
  void At(double s, double& x, double& v, double& a) const {
    x = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
    v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
    a = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]));
  }
  double Jerk(double s) const { return 6 * c[3] + s * (24 * c[4] + s * 60 * c[5]); }
};

Quintic SegmentOf(const QuinticTrajectory& t, size_t k, int joint) {
  return Quintic(t.waypoints[k][joint], t.velocities[k][joint], t.accelerations[k][joint], t.waypoints[k + 1][joint],
                 t.velocities[k + 1][joint], t.accelerations[k + 1][joint], t.knot_times[k + 1] - t.knot_times[k]);
}

// Knot velocities from the neighbouring slopes: their harmonic mean where both move the same way,
// zero where the joint turns (no overshoot past a waypoint), zero at both ends.
void SetKnotVelocities(QuinticTrajectory& t) {
  const size_t n = t.waypoints.size();
  const int dof = static_cast<int>(t.waypoints[0].size());
  t.velocities.assign(n, VecX::Zero(dof));
  t.accelerations.assign(n, VecX::Zero(dof));
  for (size_t k = 1; k + 1 < n; ++k)
    for (int j = 0; j < dof; ++j) {
      const double before = (t.waypoints[k][j] - t.waypoints[k - 1][j]) / (t.knot_times[k] - t.knot_times[k - 1]);
      const double after = (t.waypoints[k + 1][j] - t.waypoints[k][j]) / (t.knot_times[k + 1] - t.knot_times[k]);
      // The harmonic mean (Fritsch and Butland's monotone tangent): never above twice the slower
      // slope, so a short slow segment beside a long fast one is not overshot off its chord.
      t.velocities[k][j] = before * after > 0 ? 2 * before * after / (before + after) : 0.0;
    }
}

// Largest ratios of |velocity| and of |acceleration| to their limits over a dense check of segment k.
void SegmentRatios(const QuinticTrajectory& t, size_t k, const MotionLimits& limits, double& velocity,
                   double& acceleration) {
  for (int j = 0; j < t.waypoints[0].size(); ++j) {
    const Quintic q = SegmentOf(t, k, j);
    const double T = t.knot_times[k + 1] - t.knot_times[k];
    for (int i = 0; i <= kCheckSamples; ++i) {
      double x, v, a;
      q.At(T * i / kCheckSamples, x, v, a);
      velocity = std::max(velocity, std::fabs(v) / limits.max_velocity[j]);
      acceleration = std::max(acceleration, std::fabs(a) / limits.max_acceleration[j]);
    }
  }
}

// Largest ratio of |velocity| and sqrt(|acceleration|) to their limits over a dense check of
// segment k.
double SegmentRatio(const QuinticTrajectory& t, size_t k, const MotionLimits& limits) {
  double velocity = 0, acceleration = 0;
  SegmentRatios(t, k, limits, velocity, acceleration);
  return std::max(velocity, std::sqrt(acceleration));
}

// Stretches segment k by s (later knots move by the added time).
void StretchSegment(QuinticTrajectory& t, size_t k, double s) {
  const double added = (s - 1) * (t.knot_times[k + 1] - t.knot_times[k]);
  for (size_t i = k + 1; i < t.knot_times.size(); ++i) t.knot_times[i] += added;
}

void ScaleTime(QuinticTrajectory& t, double s) {
  for (auto& k : t.knot_times) k *= s;
  for (auto& v : t.velocities) v /= s;
  for (auto& a : t.accelerations) a /= s * s;
}

// The waypoints checked and without consecutive duplicates, each segment timed at the slowest
// joint's full speed (knot velocities and accelerations not yet set).
Expected<QuinticTrajectory> FullSpeedKnots(const std::vector<VecX>& waypoints, const MotionLimits& limits) {
  if (waypoints.empty()) return MakeError(ErrorCode::kInvalidArgument, "quintic interpolation: no waypoint");
  const Eigen::Index dof = waypoints[0].size();
  if (limits.max_velocity.size() != dof || limits.max_acceleration.size() != dof)
    return MakeError(ErrorCode::kInvalidArgument, "quintic interpolation: limits for " +
                                                      std::to_string(limits.max_velocity.size()) + " / " +
                                                      std::to_string(limits.max_acceleration.size()) +
                                                      " joints, waypoints have " + std::to_string(dof));
  for (Eigen::Index j = 0; j < dof; ++j)
    if (!(limits.max_velocity[j] > 0) || !(limits.max_acceleration[j] > 0) || !std::isfinite(limits.max_velocity[j]) ||
        !std::isfinite(limits.max_acceleration[j]))
      return MakeError(ErrorCode::kInvalidArgument, "quintic interpolation: joint " + std::to_string(j) +
                                                        " has a speed or acceleration limit that is not positive");
  QuinticTrajectory t;
  for (size_t k = 0; k < waypoints.size(); ++k) {
    if (waypoints[k].size() != dof || !waypoints[k].allFinite())
      return MakeError(ErrorCode::kInvalidArgument, "quintic interpolation: waypoint " + std::to_string(k) +
                                                        " has " + std::to_string(waypoints[k].size()) +
                                                        " values (expected " + std::to_string(dof) +
                                                        ") or one that is not finite");
    if (!t.waypoints.empty() && (waypoints[k] - t.waypoints.back()).cwiseAbs().maxCoeff() < 1e-12) continue;
    t.waypoints.push_back(waypoints[k]);
  }
  t.knot_times.assign(1, 0.0);
  for (size_t k = 1; k < t.waypoints.size(); ++k) {
    double T = 1e-6;
    for (Eigen::Index j = 0; j < dof; ++j)
      T = std::max(T, std::fabs(t.waypoints[k][j] - t.waypoints[k - 1][j]) / limits.max_velocity[j]);
    t.knot_times.push_back(t.knot_times.back() + T);
  }
  return t;
}

// The minimum-jerk rest-to-rest profile on [0, 1] and its first two derivatives.
double MinimumJerk(double x) { return x * x * x * (10 + x * (-15 + 6 * x)); }
double MinimumJerkRate(double x) { return 30 * x * x * (1 + x * (-2 + x)); }
double MinimumJerkAcceleration(double x) { return 60 * x * (1 + x * (-3 + 2 * x)); }

// The x in [0, 1] where MinimumJerk(x) = y (bisection: the profile rises monotonically).
double InverseMinimumJerk(double y) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) (MinimumJerk(0.5 * (lo + hi)) < y ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

}  // namespace

Expected<QuinticTrajectory> FitQuinticWholePath(const std::vector<VecX>& waypoints, const MotionLimits& limits) {
  auto knots = FullSpeedKnots(waypoints, limits);
  if (!knots.ok()) return knots.error();
  QuinticTrajectory t = std::move(knots).value();
  // The path's own parameter u: the knot times at full speed, with its tangents dq/du at the
  // knots (the neighbouring slopes' mean, zero where a joint turns).
  SetKnotVelocities(t);
  if (t.waypoints.size() < 2) return t;
  const std::vector<double> u = t.knot_times;
  const std::vector<VecX> tangent = t.velocities;
  // One minimum-jerk profile u(t) over the whole path, in unit time: each knot's time, velocity
  // tangent * du/dt and acceleration tangent * d2u/dt2 (the path's curvature between knots is the
  // quintics' own).
  const double U = u.back();
  for (size_t k = 0; k < u.size(); ++k) {
    const double x = k + 1 == u.size() ? 1.0 : InverseMinimumJerk(u[k] / U);
    t.knot_times[k] = x;
    t.velocities[k] = tangent[k] * (U * MinimumJerkRate(x));
    t.accelerations[k] = tangent[k] * (U * MinimumJerkAcceleration(x));
  }
  // Time scales knot velocities by 1/s and accelerations by 1/s^2, so one stretch by the worst
  // ratio the dense check sees meets every limit; a little margin covers what falls between.
  ScaleTime(t, LimitRatio(t, limits) * 1.001);
  return t;
}

Expected<QuinticTrajectory> FitQuintic(const std::vector<VecX>& waypoints, const MotionLimits& limits) {
  auto knots = FullSpeedKnots(waypoints, limits);
  if (!knots.ok()) return knots.error();
  QuinticTrajectory t = std::move(knots).value();
  // From full speed everywhere, every segment that breaks a limit is stretched by its own ratio,
  // knot velocities recomputed, until none does (dense paths cruise through their knots instead
  // of stopping at each, ours).
  SetKnotVelocities(t);
  for (int round = 0; round < kStretchRounds; ++round) {
    bool stretched = false;
    for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) {
      const double ratio = SegmentRatio(t, k, limits);
      if (ratio > 1) {
        StretchSegment(t, k, ratio * 1.001);
        stretched = true;
      }
    }
    if (!stretched) break;
    SetKnotVelocities(t);
  }
  // Knot velocities scale with 1/time, so a uniform stretch by the worst ratio meets every limit
  // the dense check sees; a little margin covers what falls between its samples.
  const double worst = LimitRatio(t, limits);
  if (worst > 1) ScaleTime(t, worst * 1.001);
  return t;
}

namespace {

// Halvings of the segments that leave their chords before the fit gives up (ours: 2^10 pieces of
// a segment are far shorter than any path's turn).
constexpr int kChordSplitRounds = 10;

// The largest joint-space distance of segment k's curve from its chord, densely sampled.
double SegmentChordDeviation(const QuinticTrajectory& t, size_t k) {
  double worst = 0;
  VecX q, qd, qdd;
  const VecX& a = t.waypoints[k];
  const VecX chord = t.waypoints[k + 1] - a;
  const double T = t.knot_times[k + 1] - t.knot_times[k];
  for (int i = 1; i < kCheckSamples; ++i) {
    Evaluate(t, t.knot_times[k] + T * i / kCheckSamples, q, qd, qdd);
    const double along = std::clamp((q - a).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
    worst = std::max(worst, (q - a - along * chord).norm());
  }
  return worst;
}

// `fit` of the path, with every segment whose curve leaves its chord by more than
// kChordToleranceRad halved along the chord and the whole fitted again: the knot tangents of
// points on a chord lie along it, so the motion converges onto the path the planner checked (a
// carry's one long segment after a short lift bulged 40 mm below the lift into the tray deck
// before, bench task seed 13508).
Expected<QuinticTrajectory> FitOnPath(const std::vector<VecX>& waypoints, const MotionLimits& limits,
                                      Expected<QuinticTrajectory> (*fit)(const std::vector<VecX>&, const MotionLimits&)) {
  std::vector<VecX> path = waypoints;
  for (int round = 0;; ++round) {
    auto t = fit(path, limits);
    if (!t.ok()) return t;
    const std::vector<VecX>& w = t.value().waypoints;
    std::vector<VecX> finer = {w.front()};
    double worst = 0;
    for (size_t k = 0; k + 1 < w.size(); ++k) {
      const double deviation = SegmentChordDeviation(t.value(), k);
      worst = std::max(worst, deviation);
      if (deviation > kChordToleranceRad) finer.push_back(0.5 * (w[k] + w[k + 1]));
      finer.push_back(w[k + 1]);
    }
    if (finer.size() == w.size()) return t;
    if (round == kChordSplitRounds)
      return MakeError(ErrorCode::kInternal, "quintic interpolation: the timed path still leaves its checked segments by " +
                                                 std::to_string(worst) + " rad after " + std::to_string(round) +
                                                 " halvings");
    path = std::move(finer);
  }
}

}  // namespace

double MaxChordDeviation(const QuinticTrajectory& t) {
  double worst = 0;
  for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) worst = std::max(worst, SegmentChordDeviation(t, k));
  return worst;
}

Expected<QuinticTrajectory> FitPath(const std::vector<VecX>& waypoints, const MotionLimits& limits, PathTiming timing) {
  auto per_segment = FitOnPath(waypoints, limits, FitQuintic);
  if (!per_segment.ok() || timing == PathTiming::kPerSegment) return per_segment;
  auto whole = FitOnPath(waypoints, limits, FitQuinticWholePath);
  // Both stay on the checked path; the shorter one goes.
  Expected<QuinticTrajectory> shorter = whole.ok() && whole.value().duration() < per_segment.value().duration()
                                            ? std::move(whole)
                                            : std::move(per_segment);
  if (timing == PathTiming::kShorter) return shorter;
  auto optimal = TimeOptimalTrajectory(shorter.value(), limits);
  return optimal.ok() ? std::move(optimal) : std::move(shorter);
}

void Evaluate(const QuinticTrajectory& t, double time, VecX& q, VecX& qd, VecX& qdd) {
  const int dof = static_cast<int>(t.waypoints[0].size());
  q.resize(dof);
  qd.setZero(dof);
  qdd.setZero(dof);
  if (t.waypoints.size() == 1 || time <= 0) {
    q = t.waypoints.front();
    if (t.waypoints.size() > 1) qd = t.velocities.front(), qdd = t.accelerations.front();
    return;
  }
  if (time >= t.duration()) {
    q = t.waypoints.back();
    return;
  }
  const size_t k = static_cast<size_t>(std::upper_bound(t.knot_times.begin(), t.knot_times.end(), time) -
                                       t.knot_times.begin()) - 1;
  for (int j = 0; j < dof; ++j) SegmentOf(t, k, j).At(time - t.knot_times[k], q[j], qd[j], qdd[j]);
}

SampledTrajectory Sample(QuinticTrajectory t, double period_s) {
  SampledTrajectory out;
  out.period_s = period_s;
  const int steps = static_cast<int>(std::ceil(t.duration() / period_s - 1e-9));
  if (t.duration() > 0) ScaleTime(t, steps * period_s / t.duration());
  VecX q, qd, qdd;
  for (int k = 0; k <= steps; ++k) {
    Evaluate(t, k == steps ? t.duration() : k * period_s, q, qd, qdd);
    out.q.push_back(q);
    out.qd.push_back(qd);
    out.qdd.push_back(qdd);
  }
  return out;
}

JerkStats MeasureJerk(const QuinticTrajectory& t) {
  JerkStats out;
  if (t.waypoints.size() < 2) return out;
  const int dof = static_cast<int>(t.waypoints[0].size());
  double integral = 0;  // of the jerk norm over time
  for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) {
    std::vector<Quintic> joints;
    for (int j = 0; j < dof; ++j) joints.push_back(SegmentOf(t, k, j));
    const double T = t.knot_times[k + 1] - t.knot_times[k];
    for (int i = 0; i <= kCheckSamples; ++i) {
      double sq = 0;
      for (const Quintic& q : joints) sq += q.Jerk(T * i / kCheckSamples) * q.Jerk(T * i / kCheckSamples);
      out.max = std::max(out.max, std::sqrt(sq));
      const double weight = (i == 0 || i == kCheckSamples) ? 0.5 : 1.0;  // the trapezoid rule
      integral += weight * std::sqrt(sq) * T / kCheckSamples;
    }
  }
  out.mean = t.duration() > 0 ? integral / t.duration() : 0;
  return out;
}

void LimitRatios(const QuinticTrajectory& t, const MotionLimits& limits, double& velocity, double& acceleration) {
  velocity = acceleration = 0;
  for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) SegmentRatios(t, k, limits, velocity, acceleration);
}

double LimitRatio(const QuinticTrajectory& t, const MotionLimits& limits) {
  double velocity = 0, acceleration = 0;
  LimitRatios(t, limits, velocity, acceleration);
  return std::max(velocity, std::sqrt(acceleration));
}

QuinticTrajectory Slowed(const QuinticTrajectory& trajectory, double factor) {
  if (!(factor >= 1)) ThrowInvalid("slowed: factor " + std::to_string(factor) + " is below 1");
  QuinticTrajectory out = trajectory;
  ScaleTime(out, factor);
  return out;
}

Expected<MotionLimits> ChainMotionLimits(const SerialChain& chain, double time_to_full_speed_s) {
  if (!(time_to_full_speed_s > 0))
    return MakeError(ErrorCode::kInvalidArgument, "motion limits: the time to full speed must be positive");
  MotionLimits m;
  m.max_velocity.resize(chain.dof());
  m.max_acceleration.resize(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double v = chain.joints[i].max_velocity;
    if (!(v > 0))
      return MakeError(ErrorCode::kInvalidArgument, "motion limits: joint '" + chain.joints[i].name +
                                                        "' has no speed limit in the robot description");
    m.max_velocity[i] = v;
    m.max_acceleration[i] = v / time_to_full_speed_s;
  }
  return m;
}

}  // namespace restock
