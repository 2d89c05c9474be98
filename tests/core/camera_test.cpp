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
