#include "sim/cell/robot_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <future>
#include <mutex>
#include <thread>

#include "core/backend/remote_backend.h"
#include "tests/build_paths.h"
#include "sim/task/scene_draw.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {


// The servos' steady-state tracking bound of the in-process stream (mujoco_backend_test), plus
// float32 rounding on the wire (6e-8 rad at 1 rad): the link must not add error of its own.
constexpr double kTrackingTol_rad = 0.002;
// A stop commanded within 100 ms of the last feedback (the MotoROS watchdog, docs/backend.md).
constexpr double kCellStopWithin_s = 0.1;

// The default scene with its tray draw, as `restock serve` serves it.
Scenario DefaultScene() { return LoadReachableScenario(testing::DefaultScenePath(), std::nullopt, DefaultWorldPaths()); }

std::unique_ptr<RemoteBackend> Connect(const ServedCell& cell) {
  RemoteOptions o;
  o.motion_port = cell.port();
  auto b = RemoteBackend::Connect(o);
  EXPECT_TRUE(b.ok()) << b.error().message;
  return b.ok() ? std::move(b).value() : nullptr;
}

TEST(RobotServerTest, TheCellDescribesTheSameArmAsTheSimulator) {
  ServedCell served(DefaultScene(), /*with_gl=*/false);
  ASSERT_GT(served.port(), 0);
  auto remote = Connect(served);
  ASSERT_TRUE(remote);
  MujocoBackend local(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  const BackendInfo &a = remote->Info(), &b = local.Info();
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].name, b.joints[i].name);
    EXPECT_EQ(a.joints[i].upper_rad, b.joints[i].upper_rad);
    EXPECT_EQ(a.joints[i].max_velocity_rad_s, b.joints[i].max_velocity_rad_s);
  }
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  EXPECT_EQ(a.cameras[0].name, b.cameras[0].name);
  EXPECT_TRUE(a.cameras[0].X_BC_nominal.isApprox(b.cameras[0].X_BC_nominal, 0));
  EXPECT_EQ(a.taxel_rows, b.taxel_rows);
  EXPECT_EQ(a.gripper_max_force_n, b.gripper_max_force_n);
  // Until a first command the cell waits at its first instant, and its ticks keep the link up.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(remote->link_lost());
  EXPECT_EQ(remote->ReadJointState().value().stamp_s, 0.0);
}

TEST(RobotServerTest, StreamedSetPointsAreTrackedOverTheLink) {
  ServedCell served(DefaultScene(), /*with_gl=*/false);
  auto remote = Connect(served);
  ASSERT_TRUE(remote);
  std::vector<double> q = remote->ReadJointState().value().position_rad;
  q[0] += 0.3;
  q[2] -= 0.2;
  const double t0 = remote->Now();
  testing::MoveArmTo(*remote, q, 1.0);
  const JointState js = remote->ReadJointState().value();
  for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(js.position_rad[i], q[i], kTrackingTol_rad) << i;
  // Every tick is one controller cycle of the simulator's clock.
  const double cycles = (remote->Now() - t0) / remote->Info().command_period_s;
  EXPECT_NEAR(cycles, std::round(cycles), 1e-6);
  const LinkStats stats = remote->stats();
  EXPECT_GE(stats.trajectories, 1);
  EXPECT_EQ(stats.refused_points, 0);
  // MoveArmTo's steps are half of S's speed limit: 0.3 rad take at least this many points.
  const double step = 0.5 * remote->Info().joints[0].max_velocity_rad_s * remote->Info().command_period_s;
  EXPECT_GE(stats.points_sent - stats.trajectories, static_cast<int>(std::ceil(0.3 / step)));
  remote.reset();
  served.Stop();
  // The controller executed every point but the trajectories' points 0, one a cycle.
  EXPECT_EQ(served.stats().points_executed, stats.points_sent - stats.trajectories);
  EXPECT_EQ(served.stats().points_refused, 0);
}

// Set points stop: the server's watchdog stops the arm, which holds where the stream left it.
TEST(RobotServerTest, TheWatchdogStopsTheArmWhenSetPointsStop) {
  ServedCell served(DefaultScene(), /*with_gl=*/false);
  auto remote = Connect(served);
  ASSERT_TRUE(remote);
  std::vector<double> q = remote->ReadJointState().value().position_rad;
  // Half of S's speed limit for 0.5 s, then nothing.
  const double step = 0.5 * remote->Info().joints[0].max_velocity_rad_s * remote->Info().command_period_s;
  for (int k = 0; k < 25; ++k) {
    q[0] += step;
    ASSERT_TRUE(remote->SendJointCommand({q}).ok());
    ASSERT_TRUE(remote->WaitForNextCycle().ok());
  }
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(remote->WaitForNextCycle().ok());
  const JointState js = remote->ReadJointState().value();
  EXPECT_NEAR(js.position_rad[0], q[0], kTrackingTol_rad);
  EXPECT_LT(std::fabs(js.velocity_rad_s[0]), 0.01);
  EXPECT_NE(served.log().find("watchdog: no set point for"), std::string::npos) << served.log();
  // A command after the stop starts a new trajectory at the held set point. (A loaded machine
  // may stall the stream above for longer than the watchdog allows, which starts one more: a
  // real cell does the same, so only the new one is counted.)
  const int before = remote->stats().trajectories;
  q[0] -= step;
  ASSERT_TRUE(remote->SendJointCommand({q}).ok());
  ASSERT_TRUE(remote->WaitForNextCycle().ok());
  EXPECT_EQ(remote->stats().trajectories, before + 1);
  remote.reset();
  served.Stop();
  EXPECT_GE(served.stats().watchdog_stops, 1);
}

TEST(RobotServerTest, CommandsOutsideTheLimitsNeverLeaveTheClient) {
  ServedCell served(DefaultScene(), /*with_gl=*/false);
  auto remote = Connect(served);
  ASSERT_TRUE(remote);
  std::vector<double> q = remote->ReadJointState().value().position_rad;
  std::vector<double> far = q;
  far[1] = remote->Info().joints[1].upper_rad + 0.01;
  const Status outside = remote->SendJointCommand({far});
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("joint L: commanded position"), std::string::npos) << outside.error().message;
  std::vector<double> fast = q;
  fast[0] += 0.5;  // 25 rad/s in one cycle
  const Status over = remote->SendJointCommand({fast});
  ASSERT_FALSE(over.ok());
  EXPECT_NE(over.error().message.find("over the limit"), std::string::npos);
  EXPECT_EQ(remote->stats().points_sent, 0);
  remote.reset();
  served.Stop();
  EXPECT_EQ(served.stats().points_executed, 0);
}

TEST(RobotServerTest, GripperAndCameraWorkOverTheLink) {
  ServedCell served(DefaultScene(), /*with_gl=*/true);
  auto remote = Connect(served);
  ASSERT_TRUE(remote);
  GripperCommand close;
  close.opening_m = 0.02;
  ASSERT_TRUE(remote->SendGripperCommand(close).ok());
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(remote->WaitForNextCycle().ok());
  EXPECT_NEAR(remote->ReadGripper().value().opening_m, 0.02, 0.001);
  const Status bad = remote->SendGripperCommand({GripperCommand::Mode::kForce, 0, 1e6});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("grasp force 1000000"), std::string::npos);

  const CameraInfo& tray = remote->Info().cameras.front();
  auto frame = remote->CaptureDepth(tray.name);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_EQ(frame.value().camera, tray.name);
  EXPECT_EQ(frame.value().image.intrinsics.width, tray.intrinsics.width);
  ASSERT_EQ(frame.value().image.depth_m.size(), static_cast<size_t>(tray.intrinsics.width) * tray.intrinsics.height);
  size_t finite = 0;
  for (float d : frame.value().image.depth_m) finite += std::isfinite(d) && d >= tray.min_range_m && d <= tray.max_range_m;
  EXPECT_GT(finite, frame.value().image.depth_m.size() / 2);
  const auto missing = remote->CaptureDepth("roof");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  // The link survives the render: ticks resume.
  EXPECT_TRUE(remote->WaitForNextCycle().ok());
  EXPECT_FALSE(remote->link_lost());
}

// The cell goes silent: the client declares the link lost and sends STOP_MOTION within 100 ms.
TEST(RobotServerTest, ALostLinkIsDetectedAndAStopCommandedWithin100Ms) {
  auto served = std::make_unique<ServedCell>(DefaultScene(), /*with_gl=*/false);
  auto remote = Connect(*served);
  ASSERT_TRUE(remote);
  ASSERT_TRUE(remote->SendGripperCommand({}).ok());  // the cell's clock runs from a first command
  ASSERT_TRUE(remote->WaitForNextCycle().ok());
  served.reset();  // the server process ends: every link closes
  const auto t0 = std::chrono::steady_clock::now();
  while (!remote->link_lost() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(remote->link_lost());
  const LinkStats s = remote->stats();
  EXPECT_LT(s.loss_detected_wall_s - s.last_feedback_wall_s, kCellStopWithin_s);
  const auto js = remote->ReadJointState();
  ASSERT_FALSE(js.ok());
  EXPECT_EQ(js.error().code, ErrorCode::kLinkLost);
  EXPECT_NE(js.error().message.find("link lost"), std::string::npos);
  EXPECT_EQ(remote->SendJointCommand({{0, 0, 0, 0, 0, 0, 0}}).error().code, ErrorCode::kLinkLost);
}

}  // namespace
}  // namespace restock
