#include "sim/world/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sensors/ground_truth.h"
#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// Products standing on a board or the tray must stay put: under 1 mm of drift and 0.2 deg of
// rotation (tilt or spin) in 2 s of simulated time with the arm held still.
constexpr double kDrift_m = 0.001;
constexpr double kRotation_deg = 0.2;

class StandingProductsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(StandingProductsTest, StayAtRest) {
  auto world = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/" + GetParam(), 0.3);
  const auto before = TrueProductPoses(*world);
  world->Settle(2.0);
  const auto after = TrueProductPoses(*world);
  ASSERT_EQ(before.size(), after.size());
  for (size_t i = 0; i < before.size(); ++i) {
    const double drift = (after[i].X_BO.translation() - before[i].X_BO.translation()).norm();
    const Eigen::AngleAxisd turn(before[i].X_BO.linear().transpose() * after[i].X_BO.linear());
    EXPECT_LT(drift, kDrift_m) << after[i].instance;
    EXPECT_LT(turn.angle() * 180 / M_PI, kRotation_deg) << after[i].instance;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, StandingProductsTest, ::testing::Values("default.yaml", "set1.yaml"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           return i.param.substr(0, i.param.find('.'));
                         });

TEST(WorldTest, IdsNameEveryPartTheSensorsNeed) {
  auto world = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  const WorldIds& ids = world->ids();
  const mjModel* m = world->model();
  EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_GEOM, ids.pad_geom[0])), "pad_left");
  EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_SITE, ids.proximity_site[2])), "prox3");
  EXPECT_EQ(ids.products.size(), world->scenario().tray.size() + world->scenario().shelf.size());
  // Reset puts the arm at the scenario's initial joints.
  ASSERT_EQ(ids.arm_qpos.size(), 7u);  // the SIA5F of scenes/robot/sia5f.yaml
  for (size_t i = 0; i < ids.arm_qpos.size(); ++i)
    EXPECT_DOUBLE_EQ(world->data()->qpos[ids.arm_qpos[i]], world->scenario().initial_joints_rad[i]);
}

}  // namespace
}  // namespace restock
