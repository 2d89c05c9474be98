// Camera calibration (paper, section 2.1) in the simulated world: the reference box G stands at a
// known pose; the tray camera's estimated pose is compared with the simulator's true one.
#include "core/perception/calibration.h"

#include <gtest/gtest.h>

#include <iostream>

#include "sim/sensors/ground_truth.h"
#include "sim/cell/mujoco_backend.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// Ours: three times the tray camera's depth noise at 0.5 m (0.5 mm), and the angle that error makes
// over the reference box's 6-8 cm faces' half widths (0.2 deg ~ 0.5 mm over 14 cm). The faces-only
// estimate with a 2 mm inlier band was 1.96 mm and 0.24 deg off here.
constexpr double kTransTol_m = 0.0015;
constexpr double kRotTol_deg = 0.2;

TEST(CalibrationTest, EstimatesTheTrayCameraFromTheReferenceBox) {
  GlContext gl;
  auto world = testing::BuildWorld(testing::DataFile("calibration.yaml"), 0.3);
  MujocoBackend backend(std::move(world), &gl);
  const CameraInfo& cam = backend.Info().cameras.at(0);
  auto frame = backend.CaptureDepth(cam.name);  // with the camera's noise model
  ASSERT_TRUE(frame.ok());
  const ProductTruth truth = TrueProductPoses(backend.world()).at(0);
  ReferenceBox box;
  box.size = Vec3(0.08, 0.06, 0.10);  // product G (set2.yaml)
  box.X_BO = truth.X_BO;              // the reference's pose is what the installer measured
  // The installer's rough guess: 3 cm and 3 degrees off the true mounting.
  Pose nominal = cam.X_BC_nominal;
  nominal.translation() += Vec3(0.02, -0.015, 0.015);
  nominal.linear() = nominal.linear() * Eigen::AngleAxisd(3 * M_PI / 180, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  auto cal = CalibrateCamera(Deproject(frame.value().image), box, nominal);
  ASSERT_TRUE(cal.ok()) << (cal.ok() ? "" : cal.error().message);
  const Pose& X = cal.value().X_BC;
  const Pose& X_true = cam.X_BC_nominal;  // in the simulator the mounting pose is the true one
  const double trans = (X.translation() - X_true.translation()).norm();
  const double rot = Eigen::AngleAxisd(X.linear().transpose() * X_true.linear()).angle() * 180 / M_PI;
  std::cout << "[measured] calibration error " << trans * 1000 << " mm, " << rot << " deg (nominal was "
            << (nominal.translation() - X_true.translation()).norm() * 1000 << " mm off)\n";
  EXPECT_EQ(cal.value().faces_used, 3);
  EXPECT_TRUE(cal.value().deck_used);
  EXPECT_LT(trans, kTransTol_m);
  EXPECT_LT(rot, kRotTol_deg);
}

TEST(CalibrationTest, NoBoxInViewIsNamed) {
  PointCloud empty;
  empty.points.assign(1000, Eigen::Vector3f(0, 0, 1));
  ReferenceBox box;
  box.size = Vec3(0.08, 0.06, 0.10);
  box.X_BO = PoseFromXyzYaw(Vec3(5, 5, 0), 0);
  auto cal = CalibrateCamera(empty, box, Pose::Identity());
  ASSERT_FALSE(cal.ok());
  EXPECT_NE(cal.error().message.find("near the reference box"), std::string::npos);
}

}  // namespace
}  // namespace restock
