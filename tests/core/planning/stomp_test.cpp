#include "core/planning/stomp.h"

#include <gtest/gtest.h>

#include <chrono>

#include "tests/core/planning/planning_budget.h"
#include "tests/core/planning/planning_worlds.h"

namespace restock {
namespace {

// A point in the plane going from (-1, 0) to (1, 0) past a disc of radius 0.3 at the origin:
// clearance is the distance to the disc.
StompProblem DiscProblem() {
  StompProblem p;
  p.start = Eigen::Vector2d(-1, 0);
  p.goal = Eigen::Vector2d(1, 0);
  p.lower = Eigen::Vector2d(-2, -2);
  p.upper = Eigen::Vector2d(2, 2);
  p.clearance = [](const VecX& q) { return q.norm() - 0.3; };
  return p;
}

TEST(StompTest, GoesAroundAnObstacleOnTheStraightLine) {
  const auto r = PlanStomp(DiscProblem());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& path = r.value().waypoints;
  EXPECT_EQ(path.front(), DiscProblem().start);
  EXPECT_EQ(path.back(), DiscProblem().goal);
  // Re-checked independently, at 1 mm steps: never inside the disc.
  EXPECT_GT(MinClearanceAlong(path, DiscProblem().clearance, 0.001), 0.0);
  // Smooth: no step is much longer than the mean one (a straight detour has even steps).
  double longest = 0, total = 0;
  for (size_t k = 1; k < path.size(); ++k) {
    longest = std::max(longest, (path[k] - path[k - 1]).norm());
    total += (path[k] - path[k - 1]).norm();
  }
  EXPECT_LT(longest, 3.0 * total / (path.size() - 1));
  EXPECT_LT(total, 3.5);  // the detour around the disc is about 2.3 m; straight is 2
}

TEST(StompTest, SameSeedSamePathAndErrorsAreNamed) {
  const auto a = PlanStomp(DiscProblem()), b = PlanStomp(DiscProblem());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.value().waypoints.size(), b.value().waypoints.size());
  for (size_t k = 0; k < a.value().waypoints.size(); ++k) EXPECT_EQ(a.value().waypoints[k], b.value().waypoints[k]);
  StompProblem blocked = DiscProblem();
  blocked.goal = Eigen::Vector2d(0.1, 0);
  const auto e = PlanStomp(blocked);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("goal is in collision"), std::string::npos);
  StompProblem walled = DiscProblem();  // a wall across the whole workspace: no way through
  walled.clearance = [](const VecX& q) { return std::min(std::fabs(q.x()) - 0.05, q.norm() + 1.0); };
  StompConfig quick;
  quick.max_iterations = 20;
  const auto none = PlanStomp(walled, quick);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kNotFound);
}

// With a wall-time budget and iterations to spare, STOMP stops at most one clearance query (and
// the scheduler's slack) past the budget, with an error that says it used its budget up.
TEST(StompTest, StopsWithinOneCheckOfItsDeadline) {
  const testing::WalledPlane plane;
  StompProblem p;
  plane.SetEnds(p);
  p.clearance = &testing::WalledPlane::Clearance;
  constexpr double kBudgetS = 0.2;
  StompConfig c;
  c.max_iterations = 1000;  // far more than the budget allows
  const auto t0 = std::chrono::steady_clock::now();
  p.budget = Budget::WallTime(kBudgetS);
  const auto r = PlanStomp(p, c);
  const double spent = testing::SecondsSince(t0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("budget used up"), std::string::npos) << r.error().message;
  EXPECT_LE(spent, kBudgetS + testing::kSlowCheckS + testing::kWakeUpSlackS);
  EXPECT_GE(spent, kBudgetS - testing::kSlowCheckS);
}

// With a budget of N collision queries and iterations to spare, STOMP makes exactly N clearance
// queries besides its two checks of the ends, then says it used its budget up.
TEST(StompTest, MakesExactlyItsQueryBudget) {
  StompProblem p;
  testing::WalledPlane().SetEnds(p);
  int64_t queries = 0;
  p.clearance = [&](const VecX& q) { return ++queries, std::fabs(q.x()) - 0.2; };
  constexpr int64_t kQueries = 700;
  p.budget = Budget::Queries(kQueries);
  StompConfig c;
  c.max_iterations = 100000;  // far more than the budget allows
  const auto r = PlanStomp(p, c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("budget used up"), std::string::npos) << r.error().message;
  EXPECT_EQ(queries, kQueries + 2);
  EXPECT_EQ(p.budget.spent(), kQueries);
}

// A two-link arm (yaw, then forearm pitch) swings past a ball its forearm would hit on the
// straight joint-space path: it must lift the forearm over it.
TEST(StompTest, ArmLiftsItsForearmOverABallInTheCollisionWorld) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  StompProblem p;
  testing::SetForearmEnds(p, world);
  p.clearance = [&](const VecX& q) { return world.Clearance(q).clearance_m; };
  ASSERT_LE(MinClearanceAlong({p.start, p.goal}, p.clearance, 0.01), 0.0);  // straight would hit
  const auto r = PlanStomp(p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(MinClearanceAlong(r.value().waypoints, p.clearance, 0.005), 0.0);
  for (const auto& q : r.value().waypoints) EXPECT_TRUE(world.chain().WithinLimits(q, 1e-12));
}

}  // namespace
}  // namespace restock
