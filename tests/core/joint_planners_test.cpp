#include "core/planning/joint_planners.h"

#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "tests/core/planning_budget.h"
#include "tests/core/planning_worlds.h"

namespace restock {
namespace {

// STOMP and an OMPL planner, made by name on the same world, both lift the forearm over the ball:
// their paths join the ends and re-check clear of it at 5 mrad.
TEST(JointPlannersTest, PlannersByNameSolveTheForearmProblem) {
  SeedOmpl(1);
  const CollisionWorld world = testing::ForearmOverBallWorld();
  auto clearance = [&](const VecX& q) { return world.Clearance(q).clearance_m; };
  ASSERT_LE(MinClearanceAlong({testing::kForearmStart, testing::kForearmGoal}, clearance, 0.005), 0.0)
      << "the straight line must hit the ball for the test to mean anything";
  for (const std::string name : {"STOMP", "RRTConnect"}) {
    auto planner = MakeJointPlanner(name, world);
    ASSERT_TRUE(planner.ok()) << planner.error().message;
    const auto plan = planner.value()(testing::kForearmStart, testing::kForearmGoal);
    ASSERT_TRUE(plan.ok()) << name << ": " << plan.error().message;
    const auto& path = plan.value().waypoints;
    EXPECT_LT((path.front() - testing::kForearmStart).norm(), 1e-9) << name;
    EXPECT_LT((path.back() - testing::kForearmGoal).norm(), 1e-9) << name;
    // The default validity: 5 mm clear away from the ends, checked at 5 mrad.
    EXPECT_GT(MinClearanceAlong(path, clearance, 0.005), 0.0) << name;
    // No path is shorter than the straight line between the ends.
    EXPECT_GE(JointPathLength(path), (testing::kForearmGoal - testing::kForearmStart).norm() - 1e-9) << name;
  }
}

// A wall along the first link's way from the start's yaw to the goal's (its joint does not wrap
// around): no planner can solve it, so each runs until its budget is spent and must stop within
// one collision query (the slowest measured here) and the scheduler's slack of it.
TEST(JointPlannersTest, EveryPlannerKeepsTheSameWallTimeBudget) {
  SeedOmpl(1);
  CollisionWorld world = testing::ForearmOverBallWorld();
  CollisionShape wall;
  wall.size = Vec3(0.2, 0.01, 2.0);
  wall.X_FS.translation() = Vec3(0.2, 0, 0);
  wall.name = "wall";
  world.AddFixture(wall);
  const VecX start = Eigen::Vector2d(-0.8, 0.0), goal = Eigen::Vector2d(0.8, 0.0);
  ASSERT_FALSE(world.Check(start).colliding);
  ASSERT_FALSE(world.Check(goal).colliding);
  ASSERT_TRUE(world.Check(Eigen::Vector2d(0.0, 0.0)).colliding) << "the wall must block the yaw";
  double slowest_query_s = 0;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> joint(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)world.Clearance(Eigen::Vector2d(joint(rng), joint(rng)), 0.06);
    slowest_query_s = std::max(slowest_query_s, testing::SecondsSince(t0));
  }
  JointPlannerOptions o;
  o.time_limit_s = 0.3;
  for (const std::string& name : JointPlannerNames()) {
    auto planner = MakeJointPlanner(name, world, o);
    ASSERT_TRUE(planner.ok());
    const auto t0 = std::chrono::steady_clock::now();
    const auto plan = planner.value()(start, goal);
    const double spent = testing::SecondsSince(t0);
    ASSERT_FALSE(plan.ok()) << name;
    EXPECT_EQ(plan.error().code, ErrorCode::kNotFound) << name << ": " << plan.error().message;
    EXPECT_LE(spent, o.time_limit_s + slowest_query_s + testing::kWakeUpSlackS) << name;
    EXPECT_GE(spent, 0.9 * o.time_limit_s) << name << " gave up before its budget was spent";
  }
}

// A budget that is not a positive time is refused, naming the option.
TEST(JointPlannersTest, ABadBudgetOrMarginIsNamed) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  JointPlannerOptions o;
  o.time_limit_s = 0;
  const auto p = MakeJointPlanner("STOMP", world, o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("time_limit_s"), std::string::npos) << p.error().message;
  o.time_limit_s = 1;
  o.validity.margin_m = -0.001;
  const auto q = MakeJointPlanner("RRTConnect", world, o);
  ASSERT_TRUE(q.ok());  // the validity is checked per call: it is a property of the problem's ends too
  const auto plan = q.value()(testing::kForearmStart, testing::kForearmGoal);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("margin_m"), std::string::npos) << plan.error().message;
}

TEST(JointPlannersTest, UnknownNameListsTheKnownOnes) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  const auto p = MakeJointPlanner("RRTStar", world);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::kNotFound);
  EXPECT_NE(p.error().message.find("'RRTStar'"), std::string::npos);
  EXPECT_NE(p.error().message.find("STOMP, BKPIECE"), std::string::npos) << p.error().message;
  EXPECT_EQ(JointPlannerNames().size(), 12u);
}

// A right angle of legs 3 and 4 is 7 long; a point has no length.
TEST(JointPlannersTest, PathLengthSumsSegments) {
  EXPECT_DOUBLE_EQ(JointPathLength({Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 0), Eigen::Vector2d(3, 4)}), 7.0);
  EXPECT_DOUBLE_EQ(JointPathLength({Eigen::Vector2d(1, 1)}), 0.0);
}

// An arm without frames has no TCP to lift: the via points are refused with a message.
TEST(JointPlannersTest, RaisedPathNeedsAFrame) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  const auto via = RaisedPath(world, testing::kForearmStart, testing::kForearmGoal, 0.1);
  ASSERT_FALSE(via.ok());
  EXPECT_NE(via.error().message.find("no frame"), std::string::npos);
}

}  // namespace
}  // namespace restock
