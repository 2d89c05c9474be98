#include "core/control/grasp_force_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/control/control_fixtures.h"

namespace restock {
namespace {

constexpr double kForceTol_N = 1e-9;  // rounding only

GripperReading Reading(double fn, double ft0, double tau0, double ft1, double tau1) {
  GripperReading g;
  g.opening_m = 0.045;
  g.pads[0].normal_force_n = g.pads[1].normal_force_n = fn;
  g.pads[0].tangential_force_n = Eigen::Vector2d(0, ft0);
  g.pads[1].tangential_force_n = Eigen::Vector2d(ft1, 0);
  g.pads[0].torsional_moment_nm = tau0;
  g.pads[1].torsional_moment_nm = -tau1;
  return g;
}

TEST(GraspForceControllerTest, StaticPartIsTheLargerPadForceTimesTheSafetyFactor) {
  GraspForceConfig c;
  c.law = GraspForceLaw::kStatic;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  const GripperReading g = Reading(6, 2.0, 0.0, 1.0, 0.012);
  ASSERT_TRUE(ctl.Start(g).ok());
  auto out = ctl.Step(g);
  ASSERT_TRUE(out.ok());
  const LimitSurface ls(4);
  const double f0 = MinimumNormalForce(ls, c.pad, 2.0, 0.0).value().normal_force_n;
  const double f1 = MinimumNormalForce(ls, c.pad, 1.0, 0.012).value().normal_force_n;
  EXPECT_NEAR(out.value().static_n, c.safety_factor * std::max(f0, f1), 1e-6);
  EXPECT_NEAR(out.value().command_n, out.value().static_n, kForceTol_N);  // the static law has no f_nd
  EXPECT_GT(f1, f0);  // the torsion on pad 1 is what rules here
}

TEST(GraspForceControllerTest, NoLoadGivesTheMinimumAndTheConstantLawIgnoresTheLoad) {
  GraspForceConfig c;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  ASSERT_TRUE(ctl.Start(Reading(1, 0, 0, 0, 0)).ok());
  EXPECT_NEAR(ctl.Step(Reading(1, 0, 0, 0, 0)).value().command_n, c.min_force_n, 1e-6);
  c.law = GraspForceLaw::kConstant;
  c.constant_force_n = 7.5;
  GraspForceController constant(c, testing::kControlPeriod_s);
  ASSERT_TRUE(constant.Start(Reading(1, 0, 0, 0, 0)).ok());
  EXPECT_EQ(constant.Step(Reading(5, 3, 0.02, 3, 0.02)).value().command_n, 7.5);
}

TEST(GraspForceControllerTest, ALoadStepRaisesTheDynamicPartWhichThenDecays) {
  // Closed loop with an ideal gripper: the pads press with the force commanded a period before.
  GraspForceConfig c;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  double fn = 2;
  auto step = [&](double ft, double tau) {
    const GraspForceOutput o = ctl.Step(Reading(fn, ft, tau, ft, tau)).value();
    fn = o.command_n;
    return o;
  };
  ASSERT_TRUE(ctl.Start(Reading(fn, 0.2, 0, 0.2, 0)).ok());
  for (int k = 0; k < 50; ++k) step(0.2, 0);
  const double before = step(0.2, 0).dynamic_n;
  // A sudden pull (an operator's push, a lift-off): the pads' load jumps.
  double peak = 0;
  std::vector<double> trace;
  for (int k = 0; k < 150; ++k) {
    const GraspForceOutput o = step(1.5, 0.004);
    peak = std::max(peak, o.dynamic_n);
    trace.push_back(o.dynamic_n);
    EXPECT_LE(o.command_n, c.max_force_n + kForceTol_N);
  }
  EXPECT_LT(before, 0.05);  // steady load: no slip estimated, no dynamic force
  EXPECT_GT(peak, 0.2);     // the step is seen
  // Once the load is steady again f_nd decays with G(s)'s time constant K_dc / K_i (0.7 s): after
  // 3 s it is a few percent of its peak at most.
  EXPECT_LT(trace.back(), 0.1 * peak);
}

TEST(GraspForceControllerTest, TheStaticPartRisesAtOnceAndFallsAtTheReleaseRate) {
  GraspForceConfig c;
  c.law = GraspForceLaw::kStatic;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  const GripperReading heavy = Reading(20, 3.0, 0, 3.0, 0), light = Reading(20, 0.3, 0, 0.3, 0);
  ASSERT_TRUE(ctl.Start(light).ok());
  const double high = ctl.Step(heavy).value().static_n;
  EXPECT_NEAR(high, 1.1 * 3.0 / c.pad.mu, 1e-6);  // up within one period
  // Down: no faster than exp(-t / tau) towards the light load's 1.1 x 0.3 / mu.
  const int n = static_cast<int>(std::round(c.release_time_constant_s / testing::kControlPeriod_s));
  double after = 0;
  for (int k = 0; k < n; ++k) after = ctl.Step(light).value().static_n;
  EXPECT_NEAR(after, high * std::exp(-n * testing::kControlPeriod_s / c.release_time_constant_s), 1e-6);
  for (int k = 0; k < 20 * n; ++k) after = ctl.Step(light).value().static_n;
  EXPECT_NEAR(after, std::max(c.min_force_n, 1.1 * 0.3 / c.pad.mu), 1e-6);
}

TEST(GraspForceControllerTest, TheCommandNeverExceedsTheGrippersMaximum) {
  GraspForceConfig c;
  c.max_force_n = 12;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  ASSERT_TRUE(ctl.Start(Reading(3, 0.1, 0, 0.1, 0)).ok());
  for (int k = 0; k < 50; ++k) {
    const double s = (k % 2) ? 8.0 : 0.5;  // a violently varying load
    const GraspForceOutput o = ctl.Step(Reading(10, s, 0.05 * s, s, 0.05 * s)).value();
    EXPECT_LE(o.command_n, 12 + kForceTol_N);
    EXPECT_LE(o.static_n + o.dynamic_n, 12 + kForceTol_N);
  }
}

TEST(GraspForceControllerTest, NonFiniteReadingsAndBadSettingsAreErrors) {
  GraspForceConfig c;
  GraspForceController ctl(c, testing::kControlPeriod_s);
  GripperReading g = Reading(3, 1, 0, 1, 0);
  g.pads[1].torsional_moment_nm = std::nan("");
  auto out = ctl.Step(g);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("pad 1"), std::string::npos);
  c.law = GraspForceLaw::kConstant;
  c.constant_force_n = 100;  // over the 40 N maximum
  EXPECT_THROW(GraspForceController(c, testing::kControlPeriod_s), RestockError);
  EXPECT_FALSE(ParseGraspForceLaw("firm").ok());
  EXPECT_EQ(ParseGraspForceLaw("static").value(), GraspForceLaw::kStatic);
}

}  // namespace
}  // namespace restock
