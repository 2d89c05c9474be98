#include "sim/sensors/proximity_rays.h"

#include <gtest/gtest.h>

#include "sim/cell/mujoco_backend.h"
#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

constexpr double kRayTol = 0.001;  // required: a known distance within 1 mm, noise off

TEST(ProximityRaysTest, RayToTheTrayDeckReadsTheGeometricDistance) {
  // At the zero pose the tool points along +x over the empty middle of the tray and one sensor
  // looks straight down at the deck: compare its reading with the deck plane z = tray top.
  MujocoBackend backend(testing::BuildWorld(testing::DataFile("grasp.yaml")), nullptr);
  testing::MoveArmTo(backend, std::vector<double>(7, 0.0), 0.5);
  const World& w = backend.world();
  const mjData* d = w.data();
  int best = -1;
  double best_dz = 0;
  for (int k = 0; k < 4; ++k) {
    const int s = w.ids().proximity_site[k];
    const double dz = d->site_xmat[9 * s + 8];
    if (dz < best_dz) { best_dz = dz; best = k; }
  }
  ASSERT_GE(best, 0);
  ASSERT_LT(best_dz, -0.99) << "no sensor looks down in this pose";
  const int s = w.ids().proximity_site[best];
  const Vec3 p(d->site_xpos + 3 * s);
  const Vec3 dir(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5], d->site_xmat[9 * s + 8]);
  const double expected = (w.layout().tray_top_z() - p.z()) / dir.z();
  const Vec3 hit = p + expected * dir;
  ASSERT_LT(std::fabs(hit.x() - w.layout().tray_centre.x()), w.layout().tray_length_x / 2 - 0.05);
  auto r = backend.ReadProximity();
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r.value().in_range[best]);
  EXPECT_NEAR(r.value().distance_m[best], expected, kRayTol);
}

TEST(ProximityRaysTest, OutOfRangeReportsTheConfiguredValue) {
  auto world = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  MujocoBackend backend(std::move(world), nullptr);
  auto r = backend.ReadProximity();
  ASSERT_TRUE(r.ok());
  // In the ready pose, the upward-looking sensor 3 sees nothing within 0.3 m.
  EXPECT_FALSE(r.value().in_range[2]);
  EXPECT_DOUBLE_EQ(r.value().distance_m[2], backend.Info().proximity[2].out_of_range_value_m);
}

TEST(ProximityRaysTest, TheGripperDoesNotSeeItself) {
  // Every ray starts on the gripper's surface; were the gripper visible, a ray would read ~0.
  auto world = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  for (int k = 0; k < 4; ++k) {
    const double dist = RayDistance(world->model(), world->data(), world->ids().proximity_site[k]);
    EXPECT_TRUE(dist < 0 || dist > 0.01) << "prox" << k + 1 << " reads " << dist;
  }
}

}  // namespace
}  // namespace restock
