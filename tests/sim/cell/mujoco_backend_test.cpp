#include "sim/cell/mujoco_backend.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sensors/ground_truth.h"
#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {


// Tracking of a 50 Hz stream by PD servos with gravity compensation: a steady-state error under
// 2 mrad (0.1 deg) and one-cycle interpolation lag are what an industrial controller achieves.
constexpr double kTrackingTol_rad = 0.002;

TEST(MujocoBackendTest, DescribesTheSevenJointsWithTheirLimits) {
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  const BackendInfo& info = b.Info();
  ASSERT_EQ(info.joints.size(), 7u);
  const char* names[7] = {"S", "L", "E", "U", "R", "B", "T"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(info.joints[i].name, names[i]);
  EXPECT_NEAR(info.joints[1].upper_rad, 110 * M_PI / 180, 1e-6);  // L +-110 deg
  EXPECT_NEAR(info.joints[6].max_velocity_rad_s, 350 * M_PI / 180, 1e-3);  // T 350 deg/s
  EXPECT_DOUBLE_EQ(info.command_period_s, 0.02);
  ASSERT_EQ(info.cameras.size(), 2u);
  EXPECT_EQ(info.cameras[0].intrinsics.width, 1280);
  EXPECT_EQ(info.proximity.size(), 4u);
}

// The same stream at 1 ms and at 2 ms physics (both allowed by the scenario format).
class StreamTest : public ::testing::TestWithParam<double> {};

std::unique_ptr<World> DefaultWorldAt(double timestep_s) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario s = LoadScenario(testing::DefaultScenePath(), paths.assets_dir);
  s.timestep_s = timestep_s;
  return World::Build(std::move(s), paths);
}

TEST_P(StreamTest, StreamedSetPointsAreTrackedAndTimestamped) {
  MujocoBackend b(DefaultWorldAt(GetParam()), nullptr);
  EXPECT_DOUBLE_EQ(b.world().model()->opt.timestep, GetParam());
  const std::vector<double> q0 = b.ReadJointState().value().position_rad;
  // A 0.5 Hz cosine swing of 0.3 rad on S, L and E from rest, streamed at 50 Hz for 2 s.
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.02 * k;
    std::vector<double> q = q0;
    for (int j : {0, 1, 2}) q[j] += 0.3 * (1 - std::cos(M_PI * t));
    ASSERT_TRUE(b.SendJointCommand({q}).ok());
    auto now = b.WaitForNextCycle();
    ASSERT_TRUE(now.ok());
    EXPECT_NEAR(now.value(), t, 1e-9);
    const JointState s = b.ReadJointState().value();
    EXPECT_DOUBLE_EQ(s.stamp_s, now.value());
    for (int j : {0, 1, 2}) worst = std::max(worst, std::fabs(s.position_rad[j] - q[j]));
  }
  // Hold the last set point: the servo settles onto it.
  for (int k = 0; k < 25; ++k) ASSERT_TRUE(b.WaitForNextCycle().ok());
  const JointState s = b.ReadJointState().value();
  std::cout << "[measured] worst tracking error while moving " << worst << " rad\n";
  for (int j : {0, 1, 2}) EXPECT_NEAR(s.position_rad[j], q0[j], kTrackingTol_rad);
  // Moving, with velocity feed-forward, the error stays within a quarter of one cycle's travel at
  // the peak speed (0.3 pi rad/s x 20 ms = 19 mrad).
  EXPECT_LT(worst, 0.25 * 0.3 * M_PI * 0.02);
  // The products stay at rest (spatial velocity under 1 cm/s, 0.01 rad/s) at either step.
  using Twist = Eigen::Matrix<double, 6, 1>;
  for (const auto& p : b.world().ids().products) {
    const double speed = Eigen::Map<const Twist>(b.world().data()->cvel + 6 * p.body).norm();
    EXPECT_LT(speed, 0.01) << p.instance;
  }
}

INSTANTIATE_TEST_SUITE_P(Timesteps, StreamTest, ::testing::Values(0.001, 0.002),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return i.param == 0.001 ? std::string("1ms") : std::string("2ms");
                         });

TEST(MujocoBackendTest, BadCommandsAreRejectedAndDoNotMoveTheArm) {
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  std::vector<double> q = b.ReadJointState().value().position_rad;
  std::vector<double> jump = q;
  jump[0] += 0.5;  // 25 rad/s
  const Status s = b.SendJointCommand({jump});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("joint S"), std::string::npos);
  ASSERT_TRUE(b.WaitForNextCycle().ok());
  EXPECT_NEAR(b.ReadJointState().value().position_rad[0], q[0], 1e-3);
  GripperCommand g;
  g.mode = GripperCommand::Mode::kOpening;
  g.opening_m = 0.08;
  EXPECT_FALSE(b.SendGripperCommand(g).ok());
  g.mode = GripperCommand::Mode::kForce;
  g.force_n = NAN;
  EXPECT_FALSE(b.SendGripperCommand(g).ok());
}

TEST(MujocoBackendTest, GripperOpensToTheCommandedWidth) {
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  GripperCommand g;
  g.opening_m = 0.03;
  ASSERT_TRUE(b.SendGripperCommand(g).ok());
  for (int k = 0; k < 25; ++k) ASSERT_TRUE(b.WaitForNextCycle().ok());
  EXPECT_NEAR(b.ReadGripper().value().opening_m, 0.03, 0.0005);
}

TEST(MujocoBackendTest, ALostLinkFailsEveryCallWithLinkLost) {
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  b.InjectLinkLoss();
  EXPECT_EQ(b.ReadJointState().error().code, ErrorCode::kLinkLost);
  EXPECT_EQ(b.WaitForNextCycle().error().code, ErrorCode::kLinkLost);
  EXPECT_EQ(b.ReadProximity().error().code, ErrorCode::kLinkLost);
  EXPECT_EQ(b.ReadGripper().error().code, ErrorCode::kLinkLost);
  EXPECT_EQ(b.CaptureDepth("tray").error().code, ErrorCode::kLinkLost);
  EXPECT_EQ(b.SendJointCommand({{0, 0, 0, 0, 0, 0, 0}}).error().code, ErrorCode::kLinkLost);
}

// Each hardware fault the task's fault injection fires acts on what it names, directly on the
// backend (the whole-turn cases in fault_injection_test.cpp run in the plain suite): a dead sensor
// reads NaN and out of range, a stuck one its value, a pull of 20 N up (more than any product's
// weight, at most 1 kg) lifts a product by centimetres in 0.2 s and leaves the others alone.
TEST(MujocoBackendTest, FaultHooksActOnTheReadingsAndBodiesTheyName) {
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath(), 0.5), nullptr);
  using Fault = MujocoBackend::ProximityFault;
  b.SetProximityFault(0, {Fault::Mode::kDead, 0});
  b.SetProximityFault(1, {Fault::Mode::kStuck, 0.05});
  ASSERT_TRUE(b.WaitForNextCycle().ok());
  const ProximityReading r = b.ReadProximity().value();
  EXPECT_TRUE(std::isnan(r.distance_m[0]));
  EXPECT_FALSE(r.in_range[0]);
  EXPECT_DOUBLE_EQ(r.distance_m[1], 0.05);
  EXPECT_TRUE(r.in_range[1]);
  EXPECT_FALSE(std::isnan(r.distance_m[2]));
  const World& w = b.world();
  const int body = w.ids().products.front().body;
  const int other = w.ids().products.back().body;
  const Pose before = BodyPose(w, body), other_before = BodyPose(w, other);
  b.Pull(body, Vec3(0, 0, 20), 0.2);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(b.WaitForNextCycle().ok());
  EXPECT_GT((BodyPose(w, body).translation() - before.translation()).norm(), 0.01);
  EXPECT_LT((BodyPose(w, other).translation() - other_before.translation()).norm(), 1e-3);
  EXPECT_THROW(b.Pull(-1, Vec3::Zero(), 1), RestockError);
  EXPECT_THROW(b.KnockCamera(9, Pose::Identity()), RestockError);
}

TEST(MujocoBackendTest, DepthFramesRepeatForASeedAndNameUnknownCameras) {
  GlContext gl;
  MujocoBackend a(testing::BuildWorld(testing::DefaultScenePath()), &gl);
  MujocoBackend b(testing::BuildWorld(testing::DefaultScenePath()), &gl);
  auto fa = a.CaptureDepth("tray");
  auto fb = b.CaptureDepth("tray");
  ASSERT_TRUE(fa.ok() && fb.ok());
  const auto& da = fa.value().image.depth_m;
  const auto& db = fb.value().image.depth_m;
  ASSERT_EQ(da.size(), db.size());
  size_t same = 0, nan_pixels = 0;
  for (size_t i = 0; i < da.size(); ++i) {
    same += (da[i] == db[i]) || (std::isnan(da[i]) && std::isnan(db[i]));
    nan_pixels += std::isnan(da[i]);
  }
  EXPECT_EQ(same, da.size());
  EXPECT_GT(nan_pixels, 0u);  // the noise model invalidates edges and drops out pixels
  auto missing = a.CaptureDepth("ceiling");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("'ceiling'"), std::string::npos);
  EXPECT_NE(missing.error().message.find("tray, workspace"), std::string::npos);
}

}  // namespace
}  // namespace restock
