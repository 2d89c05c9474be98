#include "core/planning/ompl_planners.h"

#include <gtest/gtest.h>

#include <chrono>

#include "core/planning/stomp.h"
#include "tests/core/planning/planning_budget.h"
#include "tests/core/planning/planning_worlds.h"

namespace restock {
namespace {

class OmplPlannerTest : public ::testing::TestWithParam<std::string> {};

// Every planner of Figure 17a solves the forearm-over-the-ball problem on the same validity test,
// and its path, re-checked at 5 mrad steps, stays clear of the ball and within the limits.
TEST_P(OmplPlannerTest, SolvesTheForearmProblemCollisionFree) {
  SeedOmpl(1);
  const CollisionWorld world = testing::ForearmOverBallWorld();
  OmplProblem p;
  testing::SetForearmEnds(p, world);
  // No margin: the motion validator checks at the judge's 5 mrad, so nothing grazes in between.
  p.valid = [&](const VecX& q) { return world.Clearance(q).clearance_m > 0; };
  p.step_rad = 0.005;
  OmplOptions o;
  o.budget = Budget::Queries(100000);
  const auto result = PlanOmpl(GetParam(), p, o);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const auto& path = result.value().path;
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front() - p.start).norm(), 1e-9);
  EXPECT_LT((path.back() - p.goal).norm(), 1e-9);
  EXPECT_GT(MinClearanceAlong(path, [&](const VecX& q) { return world.Clearance(q).clearance_m; }, 0.005), 0.0);
  for (const auto& q : path) EXPECT_TRUE(world.chain().WithinLimits(q, 1e-12));
}

// On a problem with no solution every planner runs until its budget is spent, and stops at most
// one validity check (and the scheduler's wake-up slack) past it: no motion is checked and no
// state tested once the budget has passed.
TEST_P(OmplPlannerTest, StopsWithinOneCheckOfItsBudget) {
  SeedOmpl(1);
  const testing::WalledPlane plane;
  OmplProblem p;
  plane.SetEnds(p);
  p.valid = [](const VecX& q) { return testing::WalledPlane::Clearance(q) > 0; };
  const double budget_s = 0.2;
  OmplOptions o;
  o.budget = Budget::WallTime(budget_s);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = PlanOmpl(GetParam(), p, o);
  const double spent = testing::SecondsSince(t0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound) << r.error().message;
  EXPECT_LE(spent, budget_s + testing::kSlowCheckS + testing::kWakeUpSlackS);
  EXPECT_GE(spent, budget_s - testing::kSlowCheckS);  // it used its budget, it did not give up
}

// A budget of N collision queries tests exactly N states besides the start and the goal, on a
// problem with no solution: every planner uses all of it, and none tests a state past it.
TEST_P(OmplPlannerTest, TestsExactlyItsQueryBudget) {
  SeedOmpl(1);
  constexpr int64_t kQueries = 1500;
  OmplProblem p;
  p.start = Eigen::Vector2d(-0.8, 0.0);
  p.goal = Eigen::Vector2d(0.8, 0.0);
  p.lower = Eigen::Vector2d(-1, -1);
  p.upper = Eigen::Vector2d(1, 1);
  int64_t tested = 0;
  p.valid = [&](const VecX& q) { return ++tested, std::fabs(q.x()) > 0.2; };  // a wall across the space
  OmplOptions o;
  o.budget = Budget::Queries(kQueries);
  const auto r = PlanOmpl(GetParam(), p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound) << r.error().message;
  EXPECT_NE(r.error().message.find("1500 collision queries"), std::string::npos) << r.error().message;
  EXPECT_EQ(tested, kQueries + 2) << "the start and goal are checked once each, then the budget";
  EXPECT_EQ(o.budget.spent(), kQueries);
}

// Asked to stop at the first solution, the anytime planners (which otherwise spend the whole
// budget improving it) return long before their budget is up.
TEST(OmplTest, AnytimePlannersCanStopAtTheirFirstSolution) {
  SeedOmpl(1);
  const CollisionWorld world = testing::ForearmOverBallWorld();
  OmplProblem p;
  testing::SetForearmEnds(p, world);
  p.valid = [&](const VecX& q) { return world.Clearance(q).clearance_m > 0; };
  constexpr int64_t kQueries = 2000000;
  for (const std::string name : {"PRM", "PRMstar", "RRTstar"}) {
    OmplOptions o;
    o.budget = Budget::Queries(kQueries);
    o.stop_at_first_solution = true;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = PlanOmpl(name, p, o);
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    EXPECT_LT(o.budget.spent(), kQueries / 2) << name << " used its budget";  // PRM: about 0.75 M
    EXPECT_LE(r.value().solved_s, testing::SecondsSince(t0));
  }
}

INSTANTIATE_TEST_SUITE_P(Figure17a, OmplPlannerTest, ::testing::ValuesIn(OmplPlannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(OmplTest, UnknownPlannerAndBadEndsAreNamed) {
  OmplProblem p;
  p.start = p.goal = VecX::Zero(2);
  p.lower = VecX::Constant(2, -1);
  p.upper = VecX::Constant(2, 1);
  p.valid = [](const VecX& q) { return q.norm() > 0.5; };
  const auto unknown = PlanOmpl("FMT", p);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("start is in collision"), std::string::npos);
  p.start = p.goal = VecX::Constant(2, 0.9);
  const auto bad = PlanOmpl("FMT", p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("RRTConnect"), std::string::npos);
}

}  // namespace
}  // namespace restock
