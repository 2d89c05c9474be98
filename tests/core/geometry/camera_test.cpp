#include "core/geometry/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace restock {
namespace {

constexpr double kTol = 1e-6;

TEST(CameraTest, IntrinsicsFollowTheVerticalFieldOfView) {
  const CameraIntrinsics K = IntrinsicsFromFovy(1280, 720, 58);
  // The top image edge lies at half the vertical field of view above the axis.
  EXPECT_NEAR(std::atan(K.cy / K.fy) * 2 * 180 / M_PI, 58.0, kTol);
  EXPECT_DOUBLE_EQ(K.fx, K.fy);
  EXPECT_DOUBLE_EQ(K.cx, 640);
}

TEST(CameraTest, DeprojectInvertsTheProjectionOfEveryPixelCentre) {
  DepthImage img;
  img.intrinsics = IntrinsicsFromFovy(64, 48, 45);
  img.depth_m.assign(64 * 48, 0.8f);
  img.depth_m[5] = NAN;
  const PointCloud cloud = Deproject(img);
  ASSERT_EQ(cloud.points.size(), 64u * 48u);
  EXPECT_FALSE(cloud.points[5].allFinite());
  EXPECT_EQ(cloud.CountFinite(), 64u * 48u - 1);
  for (int v = 0; v < 48; v += 7)
    for (int u = 0; u < 64; u += 9) {
      const Eigen::Vector3f& p = cloud.points[v * 64 + u];
      if (!p.allFinite()) continue;
      const auto& K = img.intrinsics;
      EXPECT_NEAR(K.fx * p.x() / p.z() + K.cx, u + 0.5, 1e-3);
      EXPECT_NEAR(K.fy * p.y() / p.z() + K.cy, v + 0.5, 1e-3);
      EXPECT_NEAR(p.z(), 0.8, 1e-6);
    }
}

// A recorded organized cloud gives back the image it was deprojected from: the intrinsics within
// float precision, every depth, and the NaNs; an unorganized or non-pinhole cloud gives none.
TEST(CameraTest, ReprojectRecoversTheDepthImageOfAnOrganizedCloud) {
  DepthImage d;
  d.intrinsics = IntrinsicsFromFovy(64, 48, 58);
  d.intrinsics.cx += 1.5;  // off-centre, to be found, not assumed
  d.depth_m.resize(64 * 48);
  for (int i = 0; i < 64 * 48; ++i) d.depth_m[i] = 0.5f + 0.001f * (i % 97);
  d.depth_m[100] = NAN;
  PointCloud cloud = Deproject(d);
  const auto back = Reproject(cloud);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->intrinsics.fx, d.intrinsics.fx, 1e-3);
  EXPECT_NEAR(back->intrinsics.fy, d.intrinsics.fy, 1e-3);
  EXPECT_NEAR(back->intrinsics.cx, d.intrinsics.cx, 1e-3);
  EXPECT_NEAR(back->intrinsics.cy, d.intrinsics.cy, 1e-3);
  EXPECT_TRUE(std::isnan(back->depth_m[100]));
  for (int i = 0; i < 64 * 48; ++i) {
    if (i != 100) {
      ASSERT_FLOAT_EQ(back->depth_m[i], d.depth_m[i]);
    }
  }
  PointCloud flat = cloud;
  flat.width = 64 * 48;
  flat.height = 1;
  EXPECT_FALSE(Reproject(flat).has_value());
  cloud.points[200].x() += 0.05f;  // a point off its pixel's ray: not a pinhole image
  EXPECT_FALSE(Reproject(cloud).has_value());
}

TEST(CameraTest, LookAtPointsTheOpticalAxisAtTheTargetWithImageDownBelowHorizon) {
  const Vec3 eye(1, 0, 0.5), target(0, 0, 0);
  const Pose X = LookAt(eye, target);
  EXPECT_NEAR((X.linear().col(2) - (target - eye).normalized()).norm(), 0, kTol);
  EXPECT_LT(X.linear().col(1).z(), 0);  // image +y (down) has a downward world component
  EXPECT_NEAR(X.linear().determinant(), 1.0, kTol);
  // Straight down is degenerate for "up"; it still gives a proper rotation.
  const Pose down = LookAt(Vec3(0, 0, 1), Vec3(0, 0, 0));
  EXPECT_NEAR(down.linear().determinant(), 1.0, kTol);
}

TEST(CameraTest, TransformMovesFinitePointsAndKeepsNaNs) {
  PointCloud c;
  c.width = 2;
  c.height = 1;
  c.points = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(NAN, NAN, NAN)};
  const PointCloud out = Transform(c, PoseFromXyzYaw(Vec3(1, 0, 0), M_PI / 2));
  EXPECT_NEAR((out.points[0] - Eigen::Vector3f(-1, 1, 3)).norm(), 0, 1e-6);
  EXPECT_FALSE(out.points[1].allFinite());
}

}  // namespace
}  // namespace restock
