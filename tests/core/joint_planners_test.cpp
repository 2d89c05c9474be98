#include "core/planning/joint_planners.h"

#include <gtest/gtest.h>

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
    const auto path = planner.value()(testing::kForearmStart, testing::kForearmGoal);
    ASSERT_TRUE(path.ok()) << name << ": " << path.error().message;
    EXPECT_LT((path.value().front() - testing::kForearmStart).norm(), 1e-9) << name;
    EXPECT_LT((path.value().back() - testing::kForearmGoal).norm(), 1e-9) << name;
    EXPECT_GT(MinClearanceAlong(path.value(), clearance, 0.005), 0.0) << name;
    // No path is shorter than the straight line between the ends.
    EXPECT_GE(JointPathLength(path.value()), (testing::kForearmGoal - testing::kForearmStart).norm() - 1e-9) << name;
  }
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
