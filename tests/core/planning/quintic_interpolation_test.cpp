#include "core/planning/quintic_interpolation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

namespace restock {
namespace {

MotionLimits Limits() {
  MotionLimits l;
  l.max_velocity = (VecX(3) << 1.0, 2.0, 0.5).finished();
  l.max_acceleration = (VecX(3) << 3.0, 5.0, 2.0).finished();
  return l;
}

std::vector<VecX> RandomPath(uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<VecX> p;
  for (int k = 0; k < n; ++k) p.push_back((VecX(3) << u(rng), u(rng), u(rng)).finished());
  return p;
}

TEST(QuinticTest, PassesThroughWaypointsAtRestAtBothEnds) {
  const auto path = RandomPath(1, 6);
  const auto t = FitQuintic(path, Limits());
  ASSERT_TRUE(t.ok()) << t.error().message;
  VecX q, qd, qdd;
  for (size_t k = 0; k < path.size(); ++k) {
    Evaluate(t.value(), t.value().knot_times[k], q, qd, qdd);
    EXPECT_LT((q - path[k]).norm(), 1e-12) << "waypoint " << k;
  }
  Evaluate(t.value(), 0, q, qd, qdd);
  EXPECT_LT(qd.norm() + qdd.norm(), 1e-12);
  Evaluate(t.value(), t.value().duration(), q, qd, qdd);
  EXPECT_LT(qd.norm() + qdd.norm(), 1e-12);
}

// Continuity in position, velocity and acceleration across every knot: the left and right limits
// agree (the polynomials meet), checked 1e-9 s either side where the change is O(jerk * 1e-9).
TEST(QuinticTest, ContinuousInPositionVelocityAndAcceleration) {
  const auto t = FitQuintic(RandomPath(2, 8), Limits()).value();
  VecX q0, v0, a0, q1, v1, a1;
  for (size_t k = 1; k + 1 < t.knot_times.size(); ++k) {
    Evaluate(t, t.knot_times[k] - 1e-9, q0, v0, a0);
    Evaluate(t, t.knot_times[k] + 1e-9, q1, v1, a1);
    EXPECT_LT((q1 - q0).cwiseAbs().maxCoeff(), 1e-8) << "knot " << k;
    EXPECT_LT((v1 - v0).cwiseAbs().maxCoeff(), 1e-6) << "knot " << k;
    EXPECT_LT((a1 - a0).cwiseAbs().maxCoeff(), 1e-5) << "knot " << k;
  }
}

// The 50 Hz samples stay within the limits, and their finite differences agree with the sampled
// velocities (to the O(period^2 * jerk) of a central difference).
TEST(QuinticTest, SamplesAt50HzWithinLimits) {
  const MotionLimits lim = Limits();
  for (uint64_t seed = 3; seed < 13; ++seed) {
    const auto fitted = FitQuintic(RandomPath(seed, 5), lim).value();
    const SampledTrajectory s = Sample(fitted);
    ASSERT_GE(s.q.size(), 2u);
    EXPECT_LT((s.q.back() - fitted.waypoints.back()).norm(), 1e-12);
    double peak_v = 0, peak_a = 0;
    for (size_t k = 0; k < s.q.size(); ++k) {
      for (int j = 0; j < 3; ++j) {
        peak_v = std::max(peak_v, std::fabs(s.qd[k][j]) / lim.max_velocity[j]);
        peak_a = std::max(peak_a, std::fabs(s.qdd[k][j]) / lim.max_acceleration[j]);
      }
      if (k > 0 && k + 1 < s.q.size()) {
        const VecX fd = (s.q[k + 1] - s.q[k - 1]) / (2 * s.period_s);
        EXPECT_LT((fd - s.qd[k]).cwiseAbs().maxCoeff(), 0.02) << "seed " << seed << " sample " << k;
      }
    }
    EXPECT_LE(peak_v, 1.0 + 1e-9) << "seed " << seed;
    EXPECT_LE(peak_a, 1.0 + 1e-9) << "seed " << seed;
    // Time-optimal within a little: some joint comes near a limit.
    EXPECT_GT(std::max(peak_v, std::sqrt(peak_a)), 0.9) << "seed " << seed;
  }
}

TEST(QuinticTest, DuplicatesOneWaypointAndBadInput) {
  std::vector<VecX> path = RandomPath(4, 3);
  path.insert(path.begin() + 1, path[1]);
  const auto t = FitQuintic(path, Limits());
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.value().waypoints.size(), 3u);
  const auto one = FitQuintic({path[0]}, Limits());
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(Sample(one.value()).q.size(), 1u);
  EXPECT_FALSE(FitQuintic({}, Limits()).ok());
  std::vector<VecX> bad = path;
  bad[2][1] = std::nan("");
  const auto nan = FitQuintic(bad, Limits());
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("waypoint 2"), std::string::npos);
  MotionLimits zero = Limits();
  zero.max_acceleration[2] = 0;
  EXPECT_NE(FitQuintic(path, zero).error().message.find("joint 2"), std::string::npos);
  EXPECT_FALSE(FitQuintic({VecX::Zero(2)}, Limits()).ok());
}

// One rest-to-rest segment x(s) = d (10 s^3 - 15 s^4 + 6 s^5), s = t / T: its jerk is
// d (60 - 360 s + 360 s^2) / T^3, largest (60 d / T^3) at both ends, and its mean magnitude over
// the segment is (40 / sqrt 3) d / T^3 (the integral of |60 - 360 s + 360 s^2| over [0, 1]).
TEST(QuinticTest, JerkOfOneSegmentMatchesTheClosedForm) {
  const double d = 0.8;
  const auto t = FitQuintic({VecX::Zero(1), VecX::Constant(1, d)}, {VecX::Constant(1, 1.0), VecX::Constant(1, 2.0)});
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t.value().waypoints.size(), 2u);
  const double T = t.value().duration();
  const JerkStats j = MeasureJerk(t.value());
  EXPECT_NEAR(j.max, 60 * d / (T * T * T), 1e-9 * j.max);
  // The trapezoid rule on 65 samples approximates the mean to well under 1%.
  EXPECT_NEAR(j.mean, 40 / std::sqrt(3.0) * d / (T * T * T), 0.01 * j.mean);
}

// A straight move through 25 evenly spaced waypoints, as the planner's straight moves are: timed
// as one move it is the closed-form minimum-jerk move over the whole distance, whose peak speed
// is 1.875 d / T and peak acceleration 5.774 d / T^2 (10 / sqrt 3); FitQuintic, which stops and
// starts through the knots, takes more than twice as long.
TEST(QuinticTest, ADenseStraightMoveTimedAsOneMove) {
  const MotionLimits lim = Limits();
  const VecX to = (VecX(3) << 0.6, -0.9, 0.3).finished();
  std::vector<VecX> path;
  for (int k = 0; k <= 24; ++k) path.push_back(to * (k / 24.0));
  double T = 0;
  for (int j = 0; j < 3; ++j)
    T = std::max({T, 1.875 * std::fabs(to[j]) / lim.max_velocity[j],
                  std::sqrt(10 / std::sqrt(3.0) * std::fabs(to[j]) / lim.max_acceleration[j])});
  const auto whole = FitQuinticWholePath(path, lim);
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  EXPECT_NEAR(whole.value().duration(), T, 0.002 * T);
  const auto per_segment = FitQuintic(path, lim).value();
  EXPECT_GT(per_segment.duration(), 2 * whole.value().duration());
  EXPECT_LT(MaxChordDeviation(whole.value()), 1e-9);  // on the line
  EXPECT_DOUBLE_EQ(FitPath(path, lim, PathTiming::kShorter).value().duration(), whole.value().duration());
  EXPECT_DOUBLE_EQ(FitPath(path, lim, PathTiming::kPerSegment).value().duration(), per_segment.duration());
}

// Timed as one move, random paths still pass through their waypoints, start and end at rest,
// stay continuous and within every limit at 50 Hz; kShorter is never slower than the per-segment
// timing and stays within the re-check's step of the path.
TEST(QuinticTest, OneMoveKeepsWaypointsRestContinuityAndLimits) {
  const MotionLimits lim = Limits();
  int per_segment_kept = 0;
  for (uint64_t seed = 3; seed < 13; ++seed) {
    const std::vector<VecX> path = RandomPath(seed, 6);
    const auto t = FitQuinticWholePath(path, lim).value();
    VecX q, qd, qdd, q1, v1, a1;
    for (size_t k = 0; k < path.size(); ++k) {
      Evaluate(t, t.knot_times[k], q, qd, qdd);
      EXPECT_LT((q - path[k]).norm(), 1e-12) << "seed " << seed << " waypoint " << k;
      if (k == 0 || k + 1 == path.size()) EXPECT_LT(qd.norm() + qdd.norm(), 1e-9);
      if (k == 0 || k + 1 == path.size()) continue;
      Evaluate(t, t.knot_times[k] - 1e-9, q, qd, qdd);
      Evaluate(t, t.knot_times[k] + 1e-9, q1, v1, a1);
      EXPECT_LT((v1 - qd).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed << " knot " << k;
      EXPECT_LT((a1 - qdd).cwiseAbs().maxCoeff(), 1e-5) << "seed " << seed << " knot " << k;
    }
    const SampledTrajectory s = Sample(t);
    for (size_t k = 0; k < s.q.size(); ++k)
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::fabs(s.qd[k][j]), lim.max_velocity[j] * (1 + 1e-9)) << "seed " << seed;
        EXPECT_LE(std::fabs(s.qdd[k][j]), lim.max_acceleration[j] * (1 + 1e-9)) << "seed " << seed;
      }
    const QuinticTrajectory chosen = FitPath(path, lim, PathTiming::kShorter).value();
    const QuinticTrajectory per_segment = FitPath(path, lim, PathTiming::kPerSegment).value();
    EXPECT_LE(chosen.duration(), per_segment.duration());
    EXPECT_LE(MaxChordDeviation(chosen), kChordToleranceRad);
    per_segment_kept += chosen.duration() == per_segment.duration();
  }
  std::cout << "[measured] per-segment timing kept on " << per_segment_kept << " of 10 random paths\n";
}

// The largest distance of any 50 Hz sample of `t` from the polyline through `path`.
double DistanceFromPolyline(const QuinticTrajectory& t, const std::vector<VecX>& path) {
  double worst = 0;
  for (const VecX& q : Sample(t).q) {
    double nearest = INFINITY;
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const VecX chord = path[k + 1] - path[k];
      const double along = std::clamp((q - path[k]).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (q - path[k] - along * chord).norm());
    }
    worst = std::max(worst, nearest);
  }
  return worst;
}

// A short straight lift of five 10 mrad steps, then one long move off in another direction (a
// carry the planner found straight, bench task seed 13508): the per-joint tangents at the corner
// send the long segment's curve 0.08-0.10 rad off its chord (on seed 13508, 40 mm below the lift,
// into the tray deck). Every
// timing now keeps every sample within the re-check's step of the checked segments, still passes
// through each of the planner's waypoints, and a sparse turn too.
TEST(QuinticTest, EveryTimingStaysOnTheCheckedPath) {
  const MotionLimits lim = Limits();
  std::vector<VecX> lift_and_carry;
  for (int k = 0; k <= 5; ++k) lift_and_carry.push_back((VecX(3) << 0.0, 0.01 * k, 0.0).finished());
  lift_and_carry.push_back((VecX(3) << 1.6, 0.55, 0.0).finished());
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  auto draw = [&]() { return (VecX(3) << u(rng), u(rng), u(rng)).finished(); };
  const VecX start = draw(), step = draw(), turn = 0.3 * draw();
  const std::vector<VecX> sparse_turn = {start, start + step, start + 2 * step + turn};
  // Without the refinement the one-move and per-segment fits leave these paths.
  ASSERT_GT(MaxChordDeviation(FitQuinticWholePath(lift_and_carry, lim).value()), 5 * kChordToleranceRad);
  ASSERT_GT(MaxChordDeviation(FitQuintic(lift_and_carry, lim).value()), 5 * kChordToleranceRad);
  ASSERT_GT(MaxChordDeviation(FitQuintic(sparse_turn, lim).value()), 3 * kChordToleranceRad);
  for (const auto& path : {lift_and_carry, sparse_turn, RandomPath(5, 6)})
    for (PathTiming timing : {PathTiming::kPerSegment, PathTiming::kShorter, PathTiming::kTimeOptimal}) {
      const auto t = FitPath(path, lim, timing);
      ASSERT_TRUE(t.ok()) << t.error().message;
      // The sampled motion within the step (plus what 50 Hz samples of a 20 ms knot grid add).
      EXPECT_LE(DistanceFromPolyline(t.value(), path), kChordToleranceRad * 1.05) << static_cast<int>(timing);
      if (timing == PathTiming::kTimeOptimal) continue;  // its knots are on its own 20 ms grid
      for (const VecX& w : path) {
        bool kept = false;
        for (const VecX& knot : t.value().waypoints) kept |= (knot - w).norm() < 1e-12;
        EXPECT_TRUE(kept) << "a planner waypoint is no knot of timing " << static_cast<int>(timing);
      }
    }
}

// The robot description's speed limits, and accelerations that reach them in the given time.
TEST(QuinticTest, ChainMotionLimitsFromTheDescription) {
  SerialChain chain;
  for (double v : {2.0, 3.0}) {
    ChainJoint j;
    j.name = "j" + std::to_string(chain.dof());
    j.max_velocity = v;
    chain.joints.push_back(j);
  }
  const auto m = ChainMotionLimits(chain, 0.5);
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m.value().max_velocity[1], 3.0);
  EXPECT_DOUBLE_EQ(m.value().max_acceleration[1], 6.0);
  chain.joints[1].max_velocity = 0;
  const auto none = ChainMotionLimits(chain, 0.5);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("'j1'"), std::string::npos);
  EXPECT_FALSE(ChainMotionLimits(chain, 0).ok());
}

}  // namespace
}  // namespace restock
