#include "core/control/limit_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace restock {
namespace {

constexpr double kPublishedXiNu = 0.3177;   // k = 4 (from ref. [2])
constexpr double kXiNuTol = 1e-4;           // the published value's last digit
constexpr double kTableTol = 2e-3;          // table + interpolation vs a finer quadrature
constexpr double kForceTol = 5e-3;          // relative, least force recovered from a known LS load
constexpr double kExact = 1e-12;            // closed forms, relative

const LimitSurface& Ls() {
  static const LimitSurface ls(4);
  return ls;
}

TEST(LimitSurfaceTest, XiNuMatchesThePublishedValueAndTheClassicalPressures) {
  EXPECT_NEAR(XiNu(4), kPublishedXiNu, kXiNuTol);
  EXPECT_NEAR(XiNu(2), 3 * M_PI / 32, kXiNuTol);  // Hertzian: tau_max = (3 pi / 16) mu a f_n
  EXPECT_NEAR(XiNu(500), 1.0 / 3, 2e-3);         // uniform disc: tau_max = (2 / 3) mu a f_n
  EXPECT_NEAR(Ls().xi_nu(), XiNu(4), kExact);
}

TEST(LimitSurfaceTest, TheSurfaceRunsFromPureMomentToPureForceInsideTheEllipse) {
  const LimitSurfacePoint centre = LimitSurface::Integrate(4, 0);
  EXPECT_NEAR(centre.force, 0, 1e-9);
  EXPECT_NEAR(centre.moment, 1, 1e-9);
  const LimitSurfacePoint far = Ls().At(1e6);
  EXPECT_NEAR(far.force, 1, 1e-6);
  EXPECT_LT(far.moment, 1e-5);
  double min_radius = 1;
  double prev_force = 0, prev_moment = 1;
  for (double c = 1e-3; c < 1e3; c *= 1.37) {
    const LimitSurfacePoint p = Ls().At(c);
    const LimitSurfacePoint q = LimitSurface::Integrate(4, c, 400, 800);
    EXPECT_NEAR(p.force, q.force, kTableTol) << "cor " << c;
    EXPECT_NEAR(p.moment, q.moment, kTableTol) << "cor " << c;
    // Moving the COR out trades moment for force; the LS of a distributed patch lies inside
    // MuJoCo's elliptic cone f^2 + t^2 = 1 (docs/control.md uses the gap).
    EXPECT_GE(p.force, prev_force - 1e-9);
    EXPECT_LE(p.moment, prev_moment + 1e-9);
    EXPECT_LE(p.force * p.force + p.moment * p.moment, 1 + kTableTol);
    min_radius = std::min(min_radius, std::hypot(p.force, p.moment));
    prev_force = p.force;
    prev_moment = p.moment;
  }
  std::cout << "[measured] smallest |(F, T)| on the LS: " << min_radius << "\n";
  EXPECT_LT(min_radius, 0.97);  // a real bulge inward, not the ellipse itself
}

TEST(LimitSurfaceTest, PureForceNeedsFtOverMu) {
  SoftPadModel pad;
  auto f = MinimumNormalForce(Ls(), pad, 3.0, 0.0);
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f.value().normal_force_n, 3.0 / pad.mu, kExact * 5);
  EXPECT_EQ(f.value().regime, LimitSurfaceForce::Regime::kPureForce);
}

TEST(LimitSurfaceTest, PureMomentNeedsTheSoftContactPowerLaw) {
  SoftPadModel pad;
  const double tau = 0.02;
  auto f = MinimumNormalForce(Ls(), pad, 0.0, tau);
  ASSERT_TRUE(f.ok());
  const double expected = std::pow(tau / (2 * pad.mu * Ls().xi_nu() * pad.delta_m), 1 / (1 + pad.gamma));
  EXPECT_NEAR(f.value().normal_force_n, expected, kExact * expected);
  EXPECT_EQ(f.value().regime, LimitSurfaceForce::Regime::kPureMoment);
  // And that force indeed makes tau its limit.
  EXPECT_NEAR(MaxTorsionalMoment(pad, Ls().xi_nu(), expected), tau, 1e-12);
}

TEST(LimitSurfaceTest, ACombinedLoadOnTheSurfaceGivesBackItsForce) {
  // Load a pad at a known f_n and COR with the LS of an independent, finer quadrature; the solver
  // must recover that f_n and that COR.
  SoftPadModel pad;
  pad.mu = 0.45;
  for (double fn : {1.5, 8.0, 30.0})
    for (double c : {0.01, 0.1, 0.4, 1.0, 2.5, 10.0, 100.0}) {
      const LimitSurfacePoint p = LimitSurface::Integrate(4, c, 400, 800);
      const double ft = pad.mu * fn * p.force;
      const double tau = MaxTorsionalMoment(pad, XiNu(4), fn) * p.moment;
      auto f = MinimumNormalForce(Ls(), pad, ft, tau);
      ASSERT_TRUE(f.ok());
      EXPECT_NEAR(f.value().normal_force_n, fn, kForceTol * fn) << "f_n " << fn << " cor " << c;
      EXPECT_NEAR(std::log(f.value().cor), std::log(c), 0.05) << "f_n " << fn << " cor " << c;
    }
}

TEST(LimitSurfaceTest, MoreLoadNeedsMoreForceAndTheEndsJoinTheClosedForms) {
  SoftPadModel pad;
  double prev = 0;
  for (double tau = 0; tau <= 0.05; tau += 0.0025) {
    const double fn = MinimumNormalForce(Ls(), pad, 1.0, tau).value().normal_force_n;
    EXPECT_GE(fn, prev);
    prev = fn;
  }
  // A vanishing moment or force leaves the other's closed form.
  EXPECT_NEAR(MinimumNormalForce(Ls(), pad, 1.0, 1e-9).value().normal_force_n, 1.0 / pad.mu, 1e-3);
  const double pure = MinimumNormalForce(Ls(), pad, 0.0, 0.01).value().normal_force_n;
  EXPECT_NEAR(MinimumNormalForce(Ls(), pad, 1e-7, 0.01).value().normal_force_n, pure, 1e-3 * pure);
  EXPECT_EQ(MinimumNormalForce(Ls(), pad, 0, 0).value().normal_force_n, 0);
}

TEST(LimitSurfaceTest, BadLoadsAndPadsAreErrorsNamingTheValue) {
  SoftPadModel pad;
  auto nan = MinimumNormalForce(Ls(), pad, std::nan(""), 0.01);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(nan.error().message.find("nan"), std::string::npos);
  pad.mu = -0.2;
  auto bad = MinimumNormalForce(Ls(), pad, 1, 0.01);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("mu = -0.2"), std::string::npos);
  EXPECT_THROW(LimitSurface(-1), RestockError);
}

}  // namespace
}  // namespace restock
