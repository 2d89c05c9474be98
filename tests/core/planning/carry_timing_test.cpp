#include "core/planning/carry_timing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace restock {
namespace {

constexpr double kSwingRadius = 0.5;  // the TCP's distance from the swing axis [m]

// A base swing about z carrying the TCP at kSwingRadius: x_T against the swing's tangent, y_T (the
// closing axis) radial and outward, z_T up, so the swing's tangential acceleration turns a product
// hanging below the TCP about the closing axis.
SerialChain SwingChain() {
  SerialChain c;
  c.base = "base";
  ChainJoint j;
  j.name = "swing";
  j.axis_J = Vec3::UnitZ();
  j.lower = -3;
  j.upper = 3;
  j.max_velocity = 3.5;
  c.joints.push_back(j);
  ChainFrame tcp;
  tcp.name = "tcp";
  tcp.joint = 0;
  tcp.X_JF.translation() = Vec3(kSwingRadius, 0, 0);
  tcp.X_JF.linear().col(0) = -Vec3::UnitY();
  tcp.X_JF.linear().col(1) = Vec3::UnitX();
  tcp.X_JF.linear().col(2) = Vec3::UnitZ();
  c.frames.push_back(tcp);
  return c;
}

QuinticTrajectory Swing(double angle_rad) {
  MotionLimits limits;
  limits.max_velocity = VecX::Constant(1, 3.5);
  limits.max_acceleration = VecX::Constant(1, 14.0);  // full speed in 0.25 s
  return FitQuintic({VecX::Constant(1, 0.0), VecX::Constant(1, angle_rad)}, limits).value();
}

// A 0.5 kg box taken 72 mm above its centre of mass, as E was on bench task seed 9011 (inertia
// left out so the closed form below is exact).
HeldLoad HeldHigh() { return PointLoad(0.5, Vec3(0, 0, -0.072), 0.045, 0.6); }

const LimitSurface& Ls() {
  static const LimitSurface ls;
  return ls;
}

// Slowed a thousandfold the swing is a hold at rest: each pad carries half the weight by friction
// alone, so it needs m g / (2 mu).
TEST(CarryTimingTest, AtRestEachPadNeedsHalfTheWeightOverMu) {
  const HeldLoad load = HeldHigh();
  const double need = CarryNormalForceNeed(SwingChain(), 0, Swing(1.5), load, Ls(), 1000);
  EXPECT_NEAR(need, load.mass_kg * 9.81 / (2 * load.pad.mu), 1e-3);
}

// At full speed the need is the limit surface's for the swing's own derivatives: the tangential
// acceleration R qdd turns the product about the closing axis (torsion d m R qdd shared by the
// pads), the centripetal R qd^2 pulls it along the closing axis and tips it about x_T (opposite
// tangential forces a grasp width apart). Checked against the closed form at every 10 ms.
TEST(CarryTimingTest, TheNeedFollowsTheSwingsAccelerations) {
  const HeldLoad load = HeldHigh();
  const QuinticTrajectory swing = Swing(1.5);
  const double m = load.mass_kg, d = -load.com_T.z(), g = 9.81, w = load.grasp_width_m;
  double expected = 0;
  VecX q, qd, qdd;
  for (double t = 0; t <= swing.duration() + 1e-9; t += 0.01) {
    Evaluate(swing, std::min(t, swing.duration()), q, qd, qdd);
    const double Fx = -m * kSwingRadius * qdd[0], Fy = -m * kSwingRadius * qd[0] * qd[0], Fz = m * g;
    const double Mx = d * Fy, My = -d * Fx;
    const Eigen::Vector2d shared(Fx, Fz), pair(0, 2 * Mx / w);
    const double f_t = 0.5 * std::max((shared + pair).norm(), (shared - pair).norm());
    expected = std::max(expected, MinimumNormalForce(Ls(), load.pad, f_t, 0.5 * std::fabs(My)).value().normal_force_n +
                                      0.5 * std::fabs(Fy));
  }
  const double need = CarryNormalForceNeed(SwingChain(), 0, swing, load, Ls(), 1);
  EXPECT_GT(need, 24.0) << "the fast swing must ask more than the share of 40 N the carry may use";
  EXPECT_NEAR(need, expected, 0.01 * expected);  // central differences over 2 ms
}

MotionLimits SwingLimits() {
  MotionLimits limits;
  limits.max_velocity = VecX::Constant(1, 3.5);
  limits.max_acceleration = VecX::Constant(1, 14.0);
  return limits;
}

// The least uniform slowdown of `t` whose slowed trajectory's need is within `allowed` (bisection to 0.1%).
double LeastUniformSlowdown(const QuinticTrajectory& t, const HeldLoad& load, double allowed) {
  double lo = 1, hi = 10;
  while (hi / lo > 1.001) {
    const double mid = std::sqrt(lo * hi);
    (CarryNormalForceNeed(SwingChain(), 0, Slowed(t, mid), load, Ls(), 1) <= allowed ? hi : lo) = mid;
  }
  return hi;
}

// The fast swing asks more than the usable share; the timed carry holds, is never slower than the
// least uniform slowdown that holds (to its 1% confirming step), and no faster than the joints allow.
TEST(CarryTimingTest, TheCarryHoldsAndIsNoSlowerThanAUniformSlowdown) {
  const HeldLoad load = HeldHigh();
  CarryTimingConfig config;
  const double allowed = config.usable_fraction * config.max_normal_force_n;
  const QuinticTrajectory unbounded = TimeOptimalTrajectory(Swing(1.5), SwingLimits()).value();
  ASSERT_GT(CarryNormalForceNeed(SwingChain(), 0, unbounded, load, Ls(), 1), allowed);
  const QuinticTrajectory carry = TimeCarry(SwingChain(), 0, Swing(1.5), SwingLimits(), load, Ls(), config).value();
  EXPECT_LE(CarryNormalForceNeed(SwingChain(), 0, carry, load, Ls(), 1), allowed);
  const double uniform = LeastUniformSlowdown(unbounded, load, allowed) * unbounded.duration();
  EXPECT_LE(carry.duration(), uniform * 1.011);
  EXPECT_GT(carry.duration(), unbounded.duration());
  EXPECT_LE(LimitRatio(carry, SwingLimits()), 1.0);
  // The same path: it ends where the swing does, at rest.
  VecX q, qd, qdd;
  Evaluate(carry, carry.duration(), q, qd, qdd);
  EXPECT_NEAR(q[0], 1.5, 1e-9);
  EXPECT_NEAR(qd[0], 0, 1e-9);
}

// The bounds hold the centre of mass's acceleration at the knots (where the quintic takes the
// profile's own motion): r qdd along the swing's tangent and r qd^2 towards its axis, in base x, y.
TEST(CarryTimingTest, TheBoundsHoldTheProductsAccelerationAtTheKnots) {
  const HeldLoad load = HeldHigh();
  const QuinticTrajectory swing = Swing(1.5);
  const PathGrid grid = GridOfPath(swing);
  constexpr double kBound = 2.0;  // [m/s^2], well below the unbounded swing's 7
  const QuinticTrajectory t =
      TimeGrid(swing, grid, SwingLimits(), HeldAccelerationBounds(SwingChain(), 0, grid, load, kBound, 100)).value();
  double worst = 0;
  for (size_t k = 0; k < t.knot_times.size(); ++k) {
    const double th = t.waypoints[k][0], w = t.velocities[k][0], al = t.accelerations[k][0];
    const Eigen::Vector2d tangent(-std::sin(th), std::cos(th)), radial(std::cos(th), std::sin(th));
    const Eigen::Vector2d a = kSwingRadius * (al * tangent - w * w * radial);
    worst = std::max(worst, a.cwiseAbs().maxCoeff());
  }
  // Between grid points (5 mrad apart) the bound is met to first order: 1% of it.
  EXPECT_LE(worst, kBound * 1.01);
  EXPECT_GT(worst, kBound * 0.9) << "the bound must be what limits the swing";
}

// Held 6 cm behind its centre of mass the weight alone needs more than the usable 24 N: the grasp
// is near its limit and bounding cannot meet the share, so the carry goes at the slowest.
TEST(CarryTimingTest, WhereTheWeightAloneNeedsMoreTheCarryGoesAtTheSlowest) {
  HeldLoad load = HeldHigh();
  load.com_T = Vec3(0.06, 0, -0.072);
  CarryTimingConfig config;
  ASSERT_GT(CarryNormalForceNeed(SwingChain(), 0, Swing(1.5), load, Ls(), 1e6),
            config.usable_fraction * config.max_normal_force_n);
  const double unbounded = TimeOptimalTrajectory(Swing(1.5), SwingLimits()).value().duration();
  EXPECT_NEAR(TimeCarry(SwingChain(), 0, Swing(1.5), SwingLimits(), load, Ls(), config).value().duration(),
              config.max_slowdown * unbounded, 1e-9);
}

// A product held at its centre of mass swings without turning on the pads: the joints alone time it.
TEST(CarryTimingTest, AProductHeldAtItsCentreOfMassIsNotSlowed) {
  HeldLoad load = HeldHigh();
  load.com_T = Vec3::Zero();
  EXPECT_DOUBLE_EQ(TimeCarry(SwingChain(), 0, Swing(1.5), SwingLimits(), load, Ls()).value().duration(),
                   TimeOptimalTrajectory(Swing(1.5), SwingLimits()).value().duration());
}

TEST(CarryTimingTest, BadLoadsAreRefusedByName) {
  HeldLoad load = HeldHigh();
  load.mass_kg = 0;
  try {
    TimeCarry(SwingChain(), 0, Swing(1.5), SwingLimits(), load, Ls());
    FAIL() << "a massless load was accepted";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CarryNormalForceNeed(SwingChain(), 0, Swing(1.5), HeldHigh(), Ls(), 0.5), RestockError);
  EXPECT_THROW(Slowed(Swing(1.5), 0.9), RestockError);
  CarryTimingConfig config;
  config.max_slowdown = 0.5;
  EXPECT_THROW(TimeCarry(SwingChain(), 0, Swing(1.5), SwingLimits(), HeldHigh(), Ls(), config), RestockError);
}

}  // namespace
}  // namespace restock
