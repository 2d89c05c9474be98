#include "core/planning/path_parameterization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace restock {
namespace {

MotionLimits ThreeJointLimits() {
  MotionLimits l;
  l.max_velocity = (VecX(3) << 1.0, 2.0, 0.5).finished();
  l.max_acceleration = (VecX(3) << 3.0, 5.0, 2.0).finished();
  return l;
}

MotionLimits OneJointLimits(double v, double a) {
  MotionLimits l;
  l.max_velocity = VecX::Constant(1, v);
  l.max_acceleration = VecX::Constant(1, a);
  return l;
}

std::vector<VecX> RandomWaypoints(uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<VecX> p;
  for (int k = 0; k < n; ++k) p.push_back((VecX(3) << u(rng), u(rng), u(rng)).finished());
  return p;
}

// The time the profile itself takes (constant path acceleration within each grid step).
double ProfileTime(const PathGrid& g, const PathProfile& p) {
  double t = 0;
  for (size_t i = 1; i < g.size(); ++i) t += 2 * g.step / (std::sqrt(p.x[i - 1]) + std::sqrt(p.x[i]));
  return t;
}

// One joint from rest to rest over L: the fastest motion is bang-bang, 2 sqrt(L / a) when it never
// reaches v (L < v^2 / a), else a trapezoid of L / v + v / a. A quintic between knots cannot follow
// the step of the acceleration at a switch and overshoots it by up to about 15%, which the limits
// the profile is found under pay for (TimeGrid), about 7% of the time per round; the short move,
// all switches, loses most (12% measured), the long one 3%.
TEST(PathParameterizationTest, OneJointMovesBangBangOrTrapezoid) {
  struct Case {
    double length, v, a, fastest;
  };
  for (const Case& c : {Case{0.4, 2.0, 4.0, 2 * std::sqrt(0.4 / 4.0)}, Case{2.0, 1.0, 4.0, 2.0 / 1.0 + 1.0 / 4.0}}) {
    const MotionLimits limits = OneJointLimits(c.v, c.a);
    const QuinticTrajectory geometry = FitQuintic({VecX::Zero(1), VecX::Constant(1, c.length)}, limits).value();
    const QuinticTrajectory t = TimeOptimalTrajectory(geometry, limits).value();
    EXPECT_GE(t.duration(), c.fastest * (1 - 1e-3)) << "faster than the limits allow, L " << c.length;
    EXPECT_LE(t.duration(), c.fastest * 1.15) << "L " << c.length;
    EXPECT_LT(t.duration(), geometry.duration()) << "no faster than the quintic's fixed profile, L " << c.length;
    EXPECT_LE(LimitRatio(t, limits), 1.0);
  }
}

// Random paths of three joints: within every limit on a dense check, faster than the quintic
// timing they came from (which meets the same limits, so the optimum cannot be slower), no faster
// than the grid's own optimum, and on the same path from the same start to the same end, at rest.
TEST(PathParameterizationTest, RandomPathsAreFasterWithinTheLimitsOnTheSamePath) {
  const MotionLimits limits = ThreeJointLimits();
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const QuinticTrajectory geometry = FitPath(RandomWaypoints(seed, 6), limits, PathTiming::kShorter).value();
    const PathGrid grid = GridOfPath(geometry);
    const QuinticTrajectory t = TimeGrid(geometry, grid, limits).value();
    EXPECT_LE(LimitRatio(t, limits), 1.0) << "seed " << seed;
    EXPECT_LT(t.duration(), geometry.duration()) << "seed " << seed;
    const double optimum = ProfileTime(grid, TimeOptimalProfile(grid, limits));
    EXPECT_GE(t.duration(), optimum * (1 - 1e-6)) << "seed " << seed;
    EXPECT_LE(t.duration(), optimum * 1.10) << "seed " << seed << ": the knots lose more than 10% to the optimum";
    EXPECT_TRUE(t.waypoints.front().isApprox(geometry.waypoints.front(), 1e-12));
    EXPECT_TRUE(t.waypoints.back().isApprox(geometry.waypoints.back(), 1e-12));
    EXPECT_LT(t.velocities.back().norm() + t.velocities.front().norm(), 1e-12);
    // Every knot lies on the geometry (its parameter found by a fine search near the last one's).
    VecX q, qd, qdd;
    double s = 0;
    for (const VecX& knot : t.waypoints) {
      double nearest = 1e9;
      for (double u = s; u <= std::min(geometry.duration(), s + 0.5); u += 1e-4) {
        Evaluate(geometry, u, q, qd, qdd);
        if ((q - knot).norm() < nearest) nearest = (q - knot).norm(), s = u;
      }
      // A 0.1 ms search step on paths of at most 2 rad/s: 0.2 mrad.
      ASSERT_LT(nearest, 2e-4) << "seed " << seed << ": a knot off the path";
    }
  }
}

// A constraint beyond the joint limits binds: joint 0's speed capped at 0.3 rad/s by a
// PathConstraint (dq_0^2 x <= 0.09) holds along the whole timed path.
TEST(PathParameterizationTest, AnExtraConstraintBinds) {
  const MotionLimits limits = ThreeJointLimits();
  const QuinticTrajectory geometry = FitPath(RandomWaypoints(7, 4), limits, PathTiming::kShorter).value();
  const PathConstraintFn slow_joint_0 = [](const PathGrid& g, size_t i, std::vector<PathConstraint>& out) {
    out.push_back({0, g.dq[i][0] * g.dq[i][0], -1, 0.3 * 0.3});
  };
  const QuinticTrajectory t = TimeOptimalTrajectory(geometry, limits, slow_joint_0).value();
  const QuinticTrajectory free = TimeOptimalTrajectory(geometry, limits).value();
  double fastest = 0;
  for (const VecX& v : t.velocities) fastest = std::max(fastest, std::fabs(v[0]));
  EXPECT_LE(fastest, 0.3 * (1 + 1e-3));
  EXPECT_GT(fastest, 0.3 * 0.95) << "the cap must be what limits joint 0";
  EXPECT_GT(t.duration(), free.duration());
}

// A path that may not move between two points stalls there: an error that says so, not a trajectory
// of infinite time.
TEST(PathParameterizationTest, AStallIsAnError) {
  const MotionLimits limits = ThreeJointLimits();
  const QuinticTrajectory geometry = FitPath(RandomWaypoints(3, 3), limits, PathTiming::kShorter).value();
  const PathGrid grid = GridOfPath(geometry);
  const size_t middle = grid.size() / 2;
  const PathConstraintFn stop = [middle](const PathGrid&, size_t i, std::vector<PathConstraint>& out) {
    if (i == middle || i == middle + 1) out.push_back({0, 1, -1, 0});
  };
  const auto t = TimeGrid(geometry, grid, limits, stop);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("stalls"), std::string::npos) << t.error().message;
}

TEST(PathParameterizationTest, BadInputIsRefusedByName) {
  const MotionLimits limits = ThreeJointLimits();
  const QuinticTrajectory geometry = FitPath(RandomWaypoints(2, 3), limits, PathTiming::kShorter).value();
  const auto wrong = TimeOptimalTrajectory(geometry, OneJointLimits(1, 1));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("limits for 1 joints"), std::string::npos) << wrong.error().message;
  EXPECT_FALSE(TimeOptimalTrajectory(QuinticTrajectory{}, limits).ok());
  EXPECT_THROW(GridOfPath(geometry, 0), RestockError);
  EXPECT_THROW(GridOfPath(QuinticTrajectory{}), RestockError);
  // A grid of another path.
  const QuinticTrajectory other = FitPath(RandomWaypoints(4, 3), limits, PathTiming::kShorter).value();
  EXPECT_THROW(TimeGrid(geometry, GridOfPath(other), limits), RestockError);
  // A path of no length is its own timing.
  const QuinticTrajectory still = FitQuintic({VecX::Zero(3), VecX::Zero(3)}, limits).value();
  EXPECT_EQ(TimeOptimalTrajectory(still, limits).value().duration(), still.duration());
}

}  // namespace
}  // namespace restock
