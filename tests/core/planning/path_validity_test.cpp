#include "core/planning/path_validity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/planning/planning_worlds.h"

namespace restock {
namespace {

// In the forearm world at yaw 0, the forearm (2 cm capsule from x = 0.3) pitched by p passes the
// ball (3 cm at x = 0.57, 0.27 m along it) at a clearance of 0.27 sin p - 0.05.
VecX PitchedTo(double clearance_m) { return Eigen::Vector2d(0.0, std::asin((clearance_m + 0.05) / 0.27)); }

TEST(PathValidityTest, TheMarginHoldsButAtTheEnds) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  const VecX near = PitchedTo(0.003), clear = PitchedTo(0.010);
  ASSERT_NEAR(world.Clearance(near).clearance_m, 0.003, 1e-4) << "the geometry the test assumes";
  PathValidity v;
  v.margin_m = 0.005;
  const VecX far_a = Eigen::Vector2d(-2, 0), far_b = Eigen::Vector2d(2, 0);
  const StateTest test = MakeStateTest(world, v, far_a, far_b).value();
  EXPECT_FALSE(test(near));
  EXPECT_TRUE(test(clear));
  EXPECT_FALSE(test(Eigen::Vector2d(3.5, 0.0))) << "outside the joint limits";
  // The same state as a motion's end, and one 8 mrad from it (0.9 mm clear): only a collision
  // would make them invalid there.
  const VecX closer = near - Eigen::Vector2d(0, 0.008);
  ASSERT_GT(world.Clearance(closer).clearance_m, 0.0);
  EXPECT_FALSE(test(closer));
  EXPECT_TRUE(MakeStateTest(world, v, near, far_b).value()(near));
  EXPECT_TRUE(MakeStateTest(world, v, far_a, near).value()(closer));
  v.margin_m = 0;
  EXPECT_TRUE(MakeStateTest(world, v, far_a, far_b).value()(near));
}

// The forearm swung from pitch 0.5 to -0.5 passes through the ball for |p| < asin(0.05 / 0.27):
// both waypoints pass, the segment fails first at that pitch, within one 5 mrad step.
TEST(PathValidityTest, AFailureBetweenWaypointsIsFoundAndPlaced) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  PathValidity v;
  v.margin_m = 0;
  const VecX a = Eigen::Vector2d(0, 0.5), b = Eigen::Vector2d(0, -0.5);
  const StateTest test = MakeStateTest(world, v, Eigen::Vector2d(-2, 0), Eigen::Vector2d(2, 0)).value();
  ASSERT_TRUE(test(a) && test(b));
  PathFailure where;
  EXPECT_FALSE(PathPasses({a, b}, v.step_rad, test, {}, &where));
  EXPECT_EQ(where.segment, 0u);
  const double first_contact = (0.5 - std::asin(0.05 / 0.27)) / 1.0;
  EXPECT_NEAR(where.fraction, first_contact, v.step_rad / 1.0);
  EXPECT_TRUE(PathPasses({a, Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(1.0, -0.5)}, v.step_rad, test));
  // A budget already passed fails even a valid path; an empty path fails.
  EXPECT_FALSE(PathPasses({a}, v.step_rad, test, Budget::WallTime(1e-9)));
  EXPECT_FALSE(PathPasses({}, v.step_rad, test));
}

// The forearm's pitch tilts the box it carries by as much: outside the end zones a state may tilt
// it up to the bound and not past it; at the ends, or with nothing carried, only collisions count.
TEST(PathValidityTest, ACarriedObjectKeepsWithinItsTilt) {
  CollisionWorld world = testing::ForearmCarryingWorld();
  const VecX tilted = Eigen::Vector2d(0.0, 0.35), less = Eigen::Vector2d(0.0, 0.25);
  EXPECT_NEAR(CarriedTilt(world, tilted), 0.35, 1e-12);
  EXPECT_NEAR(CarriedTilt(world, Eigen::Vector2d(1.0, -0.35)), 0.35, 1e-12) << "yaw does not tilt it";
  PathValidity v;
  v.carried_tilt_rad = 0.3;
  const VecX far_a = Eigen::Vector2d(-2, 0), far_b = Eigen::Vector2d(2, 0);
  const StateTest test = MakeStateTest(world, v, far_a, far_b).value();
  ASSERT_GT(world.Clearance(tilted).clearance_m, v.margin_m) << "the states must be clear for the test to mean anything";
  ASSERT_GT(world.Clearance(less).clearance_m, v.margin_m);
  EXPECT_FALSE(test(tilted));
  EXPECT_TRUE(test(less));
  EXPECT_TRUE(MakeStateTest(world, v, tilted, far_b).value()(tilted)) << "an end is exempt";
  world.Detach();
  EXPECT_EQ(CarriedTilt(world, tilted), 0.0);
  EXPECT_TRUE(MakeStateTest(world, v, far_a, far_b).value()(tilted)) << "nothing carried";
}

TEST(PathValidityTest, BadSettingsAreNamed) {
  const CollisionWorld world = testing::ForearmOverBallWorld();
  PathValidity v;
  v.margin_m = -1;
  auto e = MakeStateTest(world, v, testing::kForearmStart, testing::kForearmGoal);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("margin_m"), std::string::npos);
  v = {};
  v.step_rad = NAN;
  e = MakeStateTest(world, v, testing::kForearmStart, testing::kForearmGoal);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("step_rad"), std::string::npos);
  v = {};
  v.carried_tilt_rad = -0.1;
  e = MakeStateTest(world, v, testing::kForearmStart, testing::kForearmGoal);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("carried_tilt_rad"), std::string::npos);
  e = MakeStateTest(world, {}, Eigen::Vector3d(0, 0, 0), testing::kForearmGoal);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("2 finite joint values"), std::string::npos);
}

}  // namespace
}  // namespace restock
