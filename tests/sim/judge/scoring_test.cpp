#include "sim/judge/scoring.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

constexpr double kTol = 1e-6;

ProductSpec Spec(int set, const std::string& label) {
  return *LoadCatalog(CatalogPath(testing::AssetsPath(), set)).value().Find(label);
}

Pose Turn(const Pose& X, const Vec3& axis_O, double angle, const Vec3& about_O) {
  // The same object turned by `angle` about an axis through `about_O`, all in the object frame.
  Pose T = Pose::Identity();
  T.translation() = about_O;
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis_O.normalized()).toRotationMatrix();
  return X * T * R * T.inverse();
}

TEST(ScoringTest, ABoxTurnedOverIsTheSameBox) {
  const ProductSpec f = Spec(2, "F");
  const Pose X = PoseFromXyzYaw(Vec3(0.5, 0.1, -0.15), 0.4);
  const Vec3 c = f.bounds.center();
  for (int axis = 0; axis < 3; ++axis) {
    const PoseError e = ComputePoseError(f, X, Turn(X, Vec3::Unit(axis), M_PI, c));
    EXPECT_NEAR(e.trans_m, 0, kTol);
    EXPECT_NEAR(e.rot_deg, 0, 1e-4);
    EXPECT_NEAR(e.tilt_deg, 0, 1e-4);
  }
  // A quarter turn about z is not a symmetry of a 170 x 50 mm box.
  EXPECT_NEAR(ComputePoseError(f, X, Turn(X, Vec3::UnitZ(), M_PI / 2, c)).rot_deg, 90, 1e-4);
}

TEST(ScoringTest, ABoxWithASquareSectionHasQuarterTurns) {
  // J is 90 x 70 x 70 mm: a quarter turn about its x axis maps it onto itself, not about z.
  const ProductSpec j = Spec(2, "J");
  const Pose X = PoseFromXyzYaw(Vec3(0.5, -0.1, -0.15), -0.7);
  const Vec3 c = j.bounds.center();
  const PoseError about_x = ComputePoseError(j, X, Turn(X, Vec3::UnitX(), M_PI / 2, c));
  EXPECT_NEAR(about_x.rot_deg, 0, 1e-4);
  EXPECT_NEAR(about_x.tilt_deg, 0, 1e-4);
  EXPECT_NEAR(about_x.yaw_deg, 0, 1e-4);
  EXPECT_NEAR(ComputePoseError(j, X, Turn(X, Vec3::UnitZ(), M_PI / 2, c)).rot_deg, 90, 1e-4);
  // 3 degrees off that symmetry is 3 degrees of error.
  const Pose off = Turn(Turn(X, Vec3::UnitX(), M_PI / 2, c), Vec3::UnitZ(), 3 * M_PI / 180, c);
  EXPECT_NEAR(ComputePoseError(j, X, off).rot_deg, 3, 1e-3);
}

TEST(ScoringTest, ACanTurnedAboutItsAxisIsTheSameCan) {
  const ProductSpec k = Spec(2, "K");
  const Pose X = PoseFromXyzYaw(Vec3(0.4, -0.2, -0.15), 1.0);
  const PoseError spun = ComputePoseError(k, X, Turn(X, Vec3::UnitZ(), 2.0, k.bounds.center()));
  EXPECT_NEAR(spun.rot_deg, 0, 1e-4);
  const PoseError tilted = ComputePoseError(k, X, Turn(X, Vec3::UnitX(), 10 * M_PI / 180, k.bounds.center()));
  EXPECT_NEAR(tilted.tilt_deg, 10, 1e-4);
}

TEST(ScoringTest, AnAsymmetricProductHasNoSymmetry) {
  const ProductSpec s = Spec(1, "spray_bottle");
  const Pose X = PoseFromXyzYaw(Vec3(0.4, 0.0, -0.15), 0.0);
  EXPECT_NEAR(ComputePoseError(s, X, Turn(X, Vec3::UnitZ(), M_PI, s.bounds.center())).rot_deg, 180, 1e-4);
}

TEST(ScoringTest, LocalizedFollowsTheGripperClearance) {
  // K: 50 mm wide in a 55 mm gripper leaves 2.5 mm each side.
  const ProductSpec k = Spec(2, "K");
  PoseError e;
  e.horizontal_m = 0.0024;
  EXPECT_TRUE(Localized(k, e));
  e.horizontal_m = 0.0026;
  EXPECT_FALSE(Localized(k, e));
  // E: 45 x 90 mm. A yaw error grows its across-width: w cos t + l sin t.
  const ProductSpec eb = Spec(2, "E");
  PoseError y;
  y.yaw_deg = 5;  // 45 cos 5 + 90 sin 5 = 52.7 mm: fits 55 mm with 1.1 mm to spare each side
  y.horizontal_m = 0.001;
  EXPECT_TRUE(Localized(eb, y));
  y.horizontal_m = 0.0013;
  EXPECT_FALSE(Localized(eb, y));
  // C is 60 mm wide: never graspable.
  EXPECT_FALSE(Graspable(Spec(2, "C")));
  EXPECT_FALSE(Localized(Spec(2, "C"), PoseError{}));
}

}  // namespace
}  // namespace restock
