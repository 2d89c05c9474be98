#include "core/planning/ompl_planners.h"

#include <gtest/gtest.h>

#include "core/planning/stomp.h"
#include "tests/core/planning_worlds.h"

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
  // A 5 mm margin keeps the dense re-check from finding a graze between OMPL's motion checks.
  p.valid = [&](const VecX& q) { return world.Clearance(q).clearance_m > 0.005; };
  OmplOptions o;
  o.time_limit_s = 0.2;
  const auto path = PlanOmpl(GetParam(), p, o);
  ASSERT_TRUE(path.ok()) << path.error().message;
  ASSERT_GE(path.value().size(), 2u);
  EXPECT_LT((path.value().front() - p.start).norm(), 1e-9);
  EXPECT_LT((path.value().back() - p.goal).norm(), 1e-9);
  EXPECT_GT(MinClearanceAlong(path.value(), [&](const VecX& q) { return world.Clearance(q).clearance_m; }, 0.005), 0.0);
  for (const auto& q : path.value()) EXPECT_TRUE(world.chain().WithinLimits(q, 1e-12));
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
