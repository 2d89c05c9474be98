#include "core/planning/collision_world.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>

namespace restock {
namespace {

// A planar two-link arm in the base xy plane: joints about z at the origin and at x = 0.3, each
// link a capsule of radius 2 cm along its x from 0 to 0.3 m (so the tip's cap reaches x = 0.62 at
// q = 0), with a frame "tip" at the end of link 2.
constexpr double kRadius = 0.02, kLength = 0.3;

SerialChain PlanarChain() {
  SerialChain c;
  c.base = "base";
  for (int i = 0; i < 2; ++i) {
    ChainJoint j;
    j.name = "j" + std::to_string(i);
    j.X_PJ.translation() = Vec3(i == 0 ? 0.0 : kLength, 0, 0);
    j.axis_J = Vec3::UnitZ();
    j.lower = -3.2;
    j.upper = 3.2;
    c.joints.push_back(j);
  }
  Pose tip = Pose::Identity();
  tip.translation() = Vec3(kLength, 0, 0);
  c.frames.push_back({"tip", 1, tip});
  return c;
}

RobotGeometry PlanarGeometry(int self_exclusion) {
  RobotGeometry g;
  g.self_exclusion = self_exclusion;
  for (int i = 0; i < 2; ++i) {
    CollisionShape s;
    s.type = CollisionShape::Type::kCapsule;
    s.size = Vec3(kRadius, kLength, 0);
    s.X_FS.translation() = Vec3(kLength / 2, 0, 0);
    s.X_FS.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();  // capsule axis along x
    s.name = "link" + std::to_string(i);
    g.shapes.push_back({i, s});
  }
  return g;
}

CollisionShape Box(const Vec3& centre, const Vec3& size, const std::string& name) {
  CollisionShape b;
  b.type = CollisionShape::Type::kBox;
  b.size = size;
  b.X_FS.translation() = centre;
  b.name = name;
  return b;
}

// FCL's capsule-box distance is iterative (GJK/EPA); 0.1 mm is far below any planning margin.
constexpr double kDistanceTol = 1e-4;

TEST(CollisionWorldTest, ClearanceToAFixtureIsTheGeometricGap) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  w.AddFixture(Box(Vec3(0.8, 0, 0), Vec3(0.1, 0.1, 0.1), "crate"));
  const VecX q = VecX::Zero(2);
  const CollisionReport r = w.Clearance(q);
  EXPECT_FALSE(r.colliding);
  EXPECT_NEAR(r.clearance_m, 0.75 - (2 * kLength + kRadius), kDistanceTol);
  EXPECT_EQ(r.robot_part, "link1");
  EXPECT_EQ(r.other, "crate");
  // Turned 90 degrees away, the elbow-to-crate gap is the distance from the link to the box.
  VecX away(2);
  away << M_PI / 2, 0;
  EXPECT_GT(w.Clearance(away).clearance_m, 0.5);
}

// FixtureClearance counts the parts before the given joint against fixtures only: link0 is 5 cm
// from one crate; link1 (the "hand") touches another, and the OctoMap does not count.
TEST(CollisionWorldTest, FixtureClearanceCountsTheArmShortOfItsHandAgainstFixturesOnly) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  w.AddFixture(Box(Vec3(0.15, 0.12, 0), Vec3(0.1, 0.1, 0.1), "near link0"));   // face at y = 0.07
  w.AddFixture(Box(Vec3(0.45, -0.07, 0), Vec3(0.1, 0.1, 0.1), "on link1"));    // face at y = -0.02
  const VecX q = VecX::Zero(2);
  const CollisionReport arm = w.FixtureClearance(q, 1, 1.0);
  EXPECT_NEAR(arm.clearance_m, 0.07 - kRadius, kDistanceTol);
  EXPECT_EQ(arm.robot_part, "link0");
  EXPECT_EQ(arm.other, "near link0");
  EXPECT_LE(w.FixtureClearance(q, 2, 1.0).clearance_m, kDistanceTol);  // the whole arm: link1 touches
  EXPECT_DOUBLE_EQ(w.FixtureClearance(q, 0, 0.3).clearance_m, 0.3);     // no part: the cap
  // An OctoMap point 1 cm from link0 does not change it (Clearance sees it).
  ASSERT_TRUE(w.SetOctomap({Vec3(0.15, -0.03, 0)}, Vec3(0.15, -1, 0), 0.01, VecX::Constant(2, 1.0), 0.0).ok());
  EXPECT_NEAR(w.FixtureClearance(q, 1, 1.0).clearance_m, 0.07 - kRadius, kDistanceTol);
  EXPECT_LT(w.Clearance(q).clearance_m, 0.07 - kRadius - 0.01);
}

TEST(CollisionWorldTest, OverlapWithAFixtureIsACollision) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  w.AddFixture(Box(Vec3(0.66, 0, 0), Vec3(0.1, 0.1, 0.1), "crate"));  // face at 0.61 < 0.62
  const CollisionReport r = w.Check(VecX::Zero(2));
  EXPECT_TRUE(r.colliding);
  EXPECT_EQ(r.robot_part, "link1");
  EXPECT_EQ(r.other, "crate");
  EXPECT_NEAR(w.Clearance(VecX::Zero(2)).clearance_m, -(2 * kLength + kRadius - 0.61), 2e-3);  // 1 cm deep
  EXPECT_THROW(w.Check(VecX::Zero(3)), RestockError);
}

TEST(CollisionWorldTest, SelfCollisionOnlyBetweenLinksFarEnoughApart) {
  // Folded back by 175 degrees, link 2 lies on link 1.
  VecX folded(2);
  folded << 0, 175 * M_PI / 180;
  EXPECT_TRUE(CollisionWorld(PlanarChain(), PlanarGeometry(0)).Check(folded).colliding);
  EXPECT_FALSE(CollisionWorld(PlanarChain(), PlanarGeometry(1)).Check(folded).colliding);
}

// Depth noise moves a surface's points along their rays: the robot's image seen from above
// (sensor at z = 2) scatters up to 6 cm towards the sensor. Points 2-5 cm above the links, on
// their rays, are its image with the depth padding and obstacles without; the same heights 5 cm
// beside the links (not on a ray through them) are kept either way.
TEST(CollisionWorldTest, TheRobotsImageNearerTheSensorAlongItsRaysIsLeftOut) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  std::vector<Vec3> above, beside;
  for (double x = 0.05; x < 0.55; x += 0.05)
    for (double dz = 0.02; dz <= 0.05; dz += 0.01) {
      above.emplace_back(x, 0, kRadius + 0.01 + dz);
      beside.emplace_back(x, 0.05 + kRadius + 0.01, kRadius + 0.01 + dz);
    }
  const Vec3 sensor(0.3, 0, 2);
  auto kept = [&](const std::vector<Vec3>& cloud, double depth_padding) {
    return w.SetOctomap(cloud, sensor, 0.01, VecX::Zero(2), 0.01, 0, depth_padding).value();
  };
  EXPECT_EQ(kept(above, 0), above.size());
  EXPECT_EQ(kept(above, 0.06), 0u);
  EXPECT_EQ(kept(beside, 0.06), beside.size());
  EXPECT_FALSE(w.SetOctomap(above, sensor, 0.01, VecX::Zero(2), 0.01, 0, -0.01).ok());
}

TEST(CollisionWorldTest, OctomapFromACloudWithoutTheRobotsOwnPoints) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  std::vector<Vec3> cloud;
  // A wall at x = 0.70 seen from x = 2, and points on the robot's own links (its image).
  for (double y = -0.2; y <= 0.2; y += 0.005)
    for (double z = -0.2; z <= 0.2; z += 0.005) cloud.emplace_back(0.70, y, z);
  const size_t wall = cloud.size();
  for (double x = 0.02; x < 0.58; x += 0.01) cloud.emplace_back(x, 0, kRadius);
  const auto kept = w.SetOctomap(cloud, Vec3(2, 0, 0), 0.02, VecX::Zero(2), 0.01);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept.value(), wall);
  // 0.70 - 0.62 less at most one voxel (the wall's voxels span [0.68, 0.70] or [0.70, 0.72]).
  const CollisionReport r = w.Clearance(VecX::Zero(2));
  EXPECT_FALSE(r.colliding);
  EXPECT_EQ(r.other, "octomap");
  EXPECT_GT(r.clearance_m, 0.08 - 0.02 - kDistanceTol);
  EXPECT_LT(r.clearance_m, 0.08 + kDistanceTol);
  // A carried 12 cm box at the tip reaches into the wall.
  w.Attach(Box(Vec3(0.06, 0, 0), Vec3(0.12, 0.04, 0.04), "product"), 0);
  const CollisionReport carried = w.Check(VecX::Zero(2));
  EXPECT_TRUE(carried.colliding);
  EXPECT_EQ(carried.robot_part, "product");
  // The contact lies where the box's end meets the wall's voxels.
  EXPECT_NEAR(carried.where_B.x(), 0.70, 0.02 + kDistanceTol);
  EXPECT_LE(std::abs(carried.where_B.y()), 0.02 + kDistanceTol);
  w.Detach();
  // Capped: the wall 8 cm away reads as the 5 cm cap.
  EXPECT_DOUBLE_EQ(w.Clearance(VecX::Zero(2), 0.05).clearance_m, 0.05);
  EXPECT_FALSE(w.Check(VecX::Zero(2)).colliding);
  EXPECT_FALSE(w.SetOctomap(cloud, Vec3(2, 0, 0), 0, VecX::Zero(2), 0.01).ok());
}

// Two sensors: a patch at x = 0.70 that only the one above sees (a dark box the other camera
// gets no depth from) stays an obstacle although the other's rays pass through it once on their
// way to the ceiling, whichever scan goes in first.
TEST(CollisionWorldTest, AnObstacleOneSensorSeesStaysWhereAnotherLooksThrough) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  SensorScan below{{}, Vec3(0.70, 0, -1.0)}, above{{}, Vec3(0.70, 0, 1.0)};
  for (double x = 0.4; x <= 1.0; x += 0.01)
    for (double y = -0.1; y <= 0.1; y += 0.01) below.points_B.emplace_back(x, y, 0.5);  // the ceiling
  for (double x = 0.70; x <= 0.74; x += 0.005)
    for (double y = -0.02; y <= 0.02; y += 0.005) above.points_B.emplace_back(x, y, 0.0);  // the box top
  ASSERT_TRUE(w.SetOctomap({below}, 0.02, VecX::Zero(2), 0.01).ok());
  EXPECT_GT(w.Clearance(VecX::Zero(2)).clearance_m, 0.3);  // the ceiling only
  for (const auto& scans : {std::vector<SensorScan>{below, above}, std::vector<SensorScan>{above, below}}) {
    const auto kept = w.SetOctomap(scans, 0.02, VecX::Zero(2), 0.01);
    ASSERT_TRUE(kept.ok());
    EXPECT_EQ(kept.value(), below.points_B.size() + above.points_B.size());
    const CollisionReport r = w.Clearance(VecX::Zero(2));
    EXPECT_EQ(r.other, "octomap");
    // The arm's tip at 0.62, the patch from 0.70 less a voxel.
    EXPECT_LT(r.clearance_m, 0.08 + kDistanceTol);
    EXPECT_GT(r.clearance_m, 0.08 - 0.02 - kDistanceTol);
  }
  EXPECT_FALSE(w.SetOctomap({below, SensorScan{{}, Vec3(NAN, 0, 0)}}, 0.02, VecX::Zero(2), 0.01).ok());
}

// OctoMap's point-cloud insertion sets OpenMP to one thread; the map leaves the caller's count.
TEST(CollisionWorldTest, MappingLeavesTheThreadCountAlone) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  std::vector<Vec3> cloud;
  for (double y = -0.1; y <= 0.1; y += 0.01) cloud.emplace_back(0.70, y, 0.0);
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  ASSERT_TRUE(w.SetOctomap(cloud, Vec3(2, 0, 0), 0.02, VecX::Zero(2), 0.01).ok());
  EXPECT_EQ(omp_get_max_threads(), 2);
  omp_set_num_threads(before);
}

// Points on a fixture's surface (a board the camera sees) stay out of the map when within the
// fixture padding: the board is modelled exactly, its noisy image would stand proud of it.
TEST(CollisionWorldTest, OctomapLeavesOutWhatFixturesExplain) {
  CollisionWorld w(PlanarChain(), PlanarGeometry(1));
  w.AddFixture(Box(Vec3(0.45, 0, -0.30), Vec3(0.3, 0.3, 0.02), "board"));  // top at z = -0.29
  std::vector<Vec3> cloud;
  for (double x = 0.32; x <= 0.58; x += 0.01)
    for (double y = -0.1; y <= 0.1; y += 0.01) cloud.emplace_back(x, y, -0.29 + 0.01 * std::sin(40 * x + 30 * y));
  cloud.emplace_back(0.45, 0.0, -0.20);  // a product's point 9 cm above the board stays
  const auto kept = w.SetOctomap(cloud, Vec3(0.45, 0, 1.0), 0.02, VecX::Zero(2), 0.01, 0.03);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept.value(), 1u);
  // Without padding only the points inside the board go.
  size_t above = 0;
  for (const auto& p : cloud) above += p.z() > -0.29;
  const auto all = w.SetOctomap(cloud, Vec3(0.45, 0, 1.0), 0.02, VecX::Zero(2), 0.01, 0.0);
  EXPECT_EQ(all.value(), above);
  EXPECT_GT(above, 100u);
}

}  // namespace
}  // namespace restock
