#include "core/control/reactive_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tests/core/control/control_fixtures.h"

namespace restock {
namespace {

using testing::PlanarArm;

constexpr double kFdStep = 1e-6;   // central differences for the independent Jacobian
constexpr double kFdTol = 1e-7;    // rad

ProximityReading Far() {
  ProximityReading r;
  r.distance_m = {0.3, 0.3, 0.3, 0.3};
  r.in_range = {false, false, false, false};
  return r;
}

ProximityReading Sensor(int i, double d) {
  ProximityReading r = Far();
  r.distance_m[i] = d;
  r.in_range[i] = true;
  return r;
}

TEST(ReactiveMotionTest, TheTriggerSwitchesOnBelowDmAndOffAboveDM) {
  const SerialChain arm = PlanarArm();
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, {}, testing::kControlPeriod_s);
  const VecX q = Eigen::Vector3d(0.3, 0.5, -0.4);
  // Sensor 1: d_m = 50 mm, d_M = 100 mm.
  const std::pair<double, bool> steps[] = {{0.20, false}, {0.06, false}, {0.049, true}, {0.08, true},
                                           {0.099, true}, {0.101, false}, {0.08, false}, {0.03, true}};
  for (const auto& [d, on] : steps) EXPECT_EQ(ctl.Step(q, Sensor(0, d)).value().active[0], on) << "d = " << d;
  // Sensor 3 has the paper's wider band: 70 / 170 mm.
  ctl.Reset();
  EXPECT_TRUE(ctl.Step(q, Sensor(2, 0.065)).value().active[2]);
  EXPECT_TRUE(ctl.Step(q, Sensor(2, 0.16)).value().active[2]);
  EXPECT_FALSE(ctl.Step(q, Sensor(2, 0.175)).value().active[2]);
}

TEST(ReactiveMotionTest, EquationFiveWithAnIndependentJacobian) {
  const SerialChain arm = PlanarArm();
  ReactiveMotionConfig cfg;
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, cfg, testing::kControlPeriod_s);
  const VecX q = Eigen::Vector3d(0.3, 0.5, -0.4);
  const double d = 0.04;
  const ReactiveMotionOutput out = ctl.Step(q, Sensor(1, d)).value();
  // f = alpha / d along -z of sensor 2: 0.005 N m / 0.04 m = 0.125 N.
  EXPECT_NEAR(out.force_B[1].norm(), cfg.alpha_nm / d, 1e-12);
  EXPECT_NEAR(out.force_B[1].norm(), 0.125, 1e-12);
  // Linear Jacobian of the sensor origin by central differences of forward kinematics.
  Eigen::Matrix<double, 3, 3> Jv;
  for (int j = 0; j < 3; ++j) {
    VecX a = q, b = q;
    a[j] += kFdStep;
    b[j] -= kFdStep;
    Jv.col(j) = (ForwardKinematics(arm, a, 1).translation() - ForwardKinematics(arm, b, 1).translation()) /
                (2 * kFdStep);
  }
  const Vec3 z_sensor = ForwardKinematics(arm, q, 1).linear().col(2);
  const VecX expected = cfg.beta_rad_per_nm * Jv.transpose() * (-cfg.alpha_nm / d * z_sensor);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(out.raw_delta_q[j], expected[j], kFdTol);
  // The displacement moves the sensor away from what it sees (against its +z).
  EXPECT_LT((Jv * out.raw_delta_q).dot(z_sensor), 0);
  // Two sensors at once superpose.
  ctl.Reset();
  ProximityReading both = Sensor(1, d);
  both.distance_m[3] = 0.03;
  both.in_range[3] = true;
  const VecX sum = ctl.Step(q, both).value().raw_delta_q;
  ctl.Reset();
  const VecX only4 = ctl.Step(q, Sensor(3, 0.03)).value().raw_delta_q;
  EXPECT_NEAR((sum - expected - only4).norm(), 0, kFdTol);
}

TEST(ReactiveMotionTest, TheLowPassHasItsNamedCutOffsOutAndBack) {
  const SerialChain arm = PlanarArm();
  ReactiveMotionConfig cfg;
  cfg.max_push_speed_m_s = 1e3;  // the filter alone (the speed limit has its own test)
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, cfg, testing::kControlPeriod_s);
  const VecX q = Eigen::Vector3d(0.3, 0.5, -0.4);
  // A held trigger is a step in delta_q; a first-order filter of cut-off f_c reaches 1 - 1/e of
  // it after one time constant 1 / (2 pi f_c) (80 ms at 2 Hz: four periods).
  const double tau = 1 / (2 * M_PI * cfg.cutoff_hz);
  const int n = static_cast<int>(std::round(tau / testing::kControlPeriod_s));
  ReactiveMotionOutput out;
  for (int k = 0; k < n; ++k) out = ctl.Step(q, Sensor(0, 0.04)).value();
  const double ratio = out.delta_q.norm() / out.raw_delta_q.norm();
  EXPECT_NEAR(ratio, 1 - std::exp(-n * testing::kControlPeriod_s / tau), 1e-9);
  EXPECT_NEAR(ratio, 1 - std::exp(-1), 0.03);
  // Released, it decays back to zero at the release cut-off (0.5 Hz: 1/e after 16 periods), so
  // the arm rejoins its plan four times slower than it left it.
  const double tau_back = 1 / (2 * M_PI * cfg.release_cutoff_hz);
  const int n_back = static_cast<int>(std::round(tau_back / testing::kControlPeriod_s));
  const double held = out.delta_q.norm();
  for (int k = 0; k < n_back; ++k) out = ctl.Step(q, Far()).value();
  EXPECT_NEAR(out.delta_q.norm() / held, std::exp(-n_back * testing::kControlPeriod_s / tau_back), 1e-9);
  EXPECT_NEAR(out.delta_q.norm() / held, std::exp(-1), 0.03);
  for (int k = 0; k < 400; ++k) out = ctl.Step(q, Far()).value();
  EXPECT_LT(out.delta_q.norm(), 1e-6);
  EXPECT_EQ(out.raw_delta_q.norm(), 0);
}

// A first sighting at the floor distance asks eq. 5 for a push of several centimetres at once;
// the push grows so that no point of the hand, the sensors' own motion plus the turn times the
// hand's reach, moves faster than max_push_speed_m_s, and it still grows to eq. 5's full size.
TEST(ReactiveMotionTest, ThePushKeepsItsSpeedLimit) {
  const SerialChain arm = PlanarArm();
  const VecX q = Eigen::Vector3d(0.3, 0.5, -0.4);
  const ReactiveMotionConfig cfg;
  auto fastest = [&](const ReactiveMotionConfig& c, int periods, VecX* end) {
    ReactiveMotionController ctl(arm, {0, 1, 2, 3}, c, testing::kControlPeriod_s);
    VecX last = VecX::Zero(3);
    double top = 0;
    for (int k = 0; k < periods; ++k) {
      const VecX dq = ctl.Step(q, Sensor(1, cfg.min_distance_m)).value().delta_q;
      for (int i = 0; i < 4; ++i) {
        const Jacobian6 J = FrameJacobian(arm, q, i);
        top = std::max(top, ((J.topRows<3>() * (dq - last)).norm() +
                             c.hand_reach_m * (J.bottomRows<3>() * (dq - last)).norm()) / testing::kControlPeriod_s);
      }
      last = dq;
    }
    if (end) *end = last;
    return top;
  };
  ReactiveMotionConfig unlimited = cfg;
  unlimited.max_push_speed_m_s = 1e3;
  EXPECT_GT(fastest(unlimited, 1, nullptr), 2 * cfg.max_push_speed_m_s);  // the case the limit is for
  VecX end;
  EXPECT_LE(fastest(cfg, 200, &end), cfg.max_push_speed_m_s * (1 + 1e-9));
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, cfg, testing::kControlPeriod_s);
  const VecX full = ctl.Step(q, Sensor(1, cfg.min_distance_m)).value().raw_delta_q;
  EXPECT_NEAR((end - full).norm(), 0, 1e-6 * full.norm());
}

TEST(ReactiveMotionTest, BadInputsAreErrorsAndBadSettingsThrow) {
  const SerialChain arm = PlanarArm();
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, {}, testing::kControlPeriod_s);
  EXPECT_FALSE(ctl.Step(Eigen::Vector2d(0, 0), Far()).ok());
  EXPECT_FALSE(ctl.Step(Eigen::Vector3d(0, std::nan(""), 0), Far()).ok());
  auto nan = ctl.Step(Eigen::Vector3d(0, 0, 0), Sensor(2, std::nan("")));
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("sensor 3"), std::string::npos);
  ReactiveMotionConfig inverted;
  inverted.triggers[1] = {0.2, 0.1};
  EXPECT_THROW(ReactiveMotionController(arm, {0, 1, 2, 3}, inverted, testing::kControlPeriod_s), RestockError);
  EXPECT_THROW(ReactiveMotionController(arm, {0, 1, 2, 9}, {}, testing::kControlPeriod_s), RestockError);
  ReactiveMotionConfig no_release, no_speed;
  no_release.release_cutoff_hz = 0;
  no_speed.max_push_speed_m_s = std::nan("");
  EXPECT_THROW(ReactiveMotionController(arm, {0, 1, 2, 3}, no_release, testing::kControlPeriod_s), RestockError);
  EXPECT_THROW(ReactiveMotionController(arm, {0, 1, 2, 3}, no_speed, testing::kControlPeriod_s), RestockError);
}

// A dead sensor (no value) is an error whatever its range flag says.
TEST(ReactiveMotionTest, ASensorThatReadsNothingIsAnError) {
  const SerialChain arm = PlanarArm();
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, {}, testing::kControlPeriod_s);
  ProximityReading dead = Far();
  dead.distance_m[3] = std::nan("");
  auto r = ctl.Step(Eigen::Vector3d(0, 0, 0), dead);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("sensor 4 reads nothing"), std::string::npos) << r.error().message;
}

// The stuck detector: the same in-range value while the sensor moves 0.8 m x 2 mrad = 1.6 mm a
// period trips after 25 periods (3.8 cm moved, past the 3 cm bound); a still arm, a noisy reading
// or a sensor out of range read the same or nearly the same legitimately and never trip it.
TEST(ReactiveMotionTest, ASensorReadingOneValueWhileItMovesIsStuck) {
  const SerialChain arm = PlanarArm();
  const ReactiveMotionConfig config;
  auto run = [&](auto reading, auto q, int periods) -> int {  // the period that failed, or -1
    ReactiveMotionController ctl(arm, {0, 1, 2, 3}, config, testing::kControlPeriod_s);
    for (int k = 0; k < periods; ++k)
      if (!ctl.Step(q(k), reading(k)).ok()) return k;
    return -1;
  };
  auto moving = [](int k) { return Eigen::Vector3d(0.002 * k, 0, 0); };
  auto still = [](int) { return Eigen::Vector3d(0.3, 0.1, 0); };
  auto stuck = [](int) { return Sensor(0, 0.08); };
  EXPECT_EQ(run(stuck, moving, 100), config.stuck_periods - 1);
  EXPECT_EQ(run(stuck, still, 100), -1);
  EXPECT_EQ(run([](int k) { return Sensor(0, 0.08 + 1e-4 * (k % 2)); }, moving, 100), -1);
  EXPECT_EQ(run([](int) { return Far(); }, moving, 100), -1);
  ReactiveMotionController ctl(arm, {0, 1, 2, 3}, config, testing::kControlPeriod_s);
  std::string message;
  for (int k = 0; k < 100 && message.empty(); ++k)
    if (auto r = ctl.Step(moving(k), Sensor(2, 0.2)); !r.ok()) message = r.error().message;
  EXPECT_NE(message.find("sensor 3 is stuck"), std::string::npos) << message;
}

}  // namespace
}  // namespace restock
