#include "sim/world/soft_pads.h"

#include "core/control/limit_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <iostream>

#include "sim/cell/mujoco_backend.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

constexpr double kWeightTol = 0.05;   // required: tangential forces sum to the weight within 5%
constexpr double kHeldDrift_m = 0.001;   // a firm grasp lets the product creep less than 1 mm
constexpr double kSlipMin_m = 0.01;      // a weak one lets it slide measurably: over 10 mm
constexpr double kSlipTol = 0.10;        // and as far as Coulomb friction predicts, within 10%

struct Grasp {
  std::unique_ptr<MujocoBackend> backend;
  int body = -1;
  double mass = 0, friction = 0;
};

// Arm at its zero pose (pads' normals horizontal), product I teleported to `origin` (its base
// centre) turned by `turn`, between the open pads; the gripper squeezes with `force_n` per pad for
// `cycles` cycles.
Grasp GraspProductIAt(const std::function<Vec3(const Vec3& tcp, const ProductSpec&)>& origin,
                      const Eigen::Quaterniond& turn, double force_n, int cycles) {
  Grasp g;
  g.backend = std::make_unique<MujocoBackend>(testing::BuildWorld(testing::DataFile("grasp.yaml")), nullptr);
  testing::MoveArmTo(*g.backend, std::vector<double>(7, 0.0), 0.3);
  World& w = g.backend->mutable_world();
  const mjModel* m = w.model();
  mjData* d = w.data();
  g.body = w.ids().products.at(0).body;
  const ProductSpec& spec = SpecOf(w.scenario().tray.at(0), w.scenario().catalogs);
  g.mass = spec.mass_kg;
  g.friction = spec.friction;
  const Vec3 p = origin(Vec3(d->site_xpos + 3 * w.ids().tcp_site), spec);
  const int q = m->jnt_qposadr[m->body_jntadr[g.body]];
  const int v = m->jnt_dofadr[m->body_jntadr[g.body]];
  for (int k = 0; k < 3; ++k) d->qpos[q + k] = p[k];
  d->qpos[q + 3] = turn.w();
  d->qpos[q + 4] = turn.x();
  d->qpos[q + 5] = turn.y();
  d->qpos[q + 6] = turn.z();
  for (int k = 0; k < 6; ++k) d->qvel[v + k] = 0;
  mj_forward(m, d);
  GripperCommand cmd;
  cmd.mode = GripperCommand::Mode::kForce;
  cmd.force_n = force_n;
  EXPECT_TRUE(g.backend->SendGripperCommand(cmd).ok());
  for (int k = 0; k < cycles; ++k) EXPECT_TRUE(g.backend->WaitForNextCycle().ok());
  return g;
}

// Box I is 0.07 x 0.045 x 0.12 standing so its 45 mm side spans the pads (world y), centred on
// the TCP (its origin is its base centre; half height 0.06); one cycle for the pads to close.
Grasp GraspProductI(double force_n) {
  return GraspProductIAt([](const Vec3& tcp, const ProductSpec&) { return Vec3(tcp - Vec3(0, 0, 0.06)); },
                         Eigen::Quaterniond::Identity(), force_n, 1);
}

double Height(const Grasp& g) { return g.backend->world().data()->xpos[3 * g.body + 2]; }

// Friction limit of a two-pad grasp holding product I's weight m g: 2 mu f_n = m g.
double FrictionLimitForce() {
  const Scenario s = LoadScenario(testing::DataFile("grasp.yaml"), DefaultWorldPaths().assets_dir);
  const ProductSpec& spec = SpecOf(s.tray.at(0), s.catalogs);
  return spec.mass_kg * 9.81 / (2 * spec.friction);
}

void Wait(Grasp& g, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds / 0.02); ++k) ASSERT_TRUE(g.backend->WaitForNextCycle().ok());
}

TEST(SoftPadsTest, HeldStillTheTangentialForcesCarryTheWeight) {
  Grasp g = GraspProductI(3 * FrictionLimitForce());
  Wait(g, 0.5);
  auto r = g.backend->ReadGripper();
  ASSERT_TRUE(r.ok());
  // Sum both pads' tangential forces in the world frame: together they hold the weight up.
  const World& w = g.backend->world();
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < 2; ++k) {
    const int s = w.ids().pad_site[k];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(w.data()->site_xmat + 9 * s);
    const PadReading& pad = r.value().pads[k];
    EXPECT_GT(pad.normal_force_n, 0.5 * 3 * FrictionLimitForce());
    sum += R * Vec3(pad.tangential_force_n.x(), pad.tangential_force_n.y(), 0);
  }
  const double weight = g.mass * 9.81;
  // The object pushes the pads down: the pads feel its weight along -z.
  std::cout << "[measured] tangential sum " << sum.transpose() << " N, weight " << weight << " N\n";
  EXPECT_NEAR(sum.z(), -weight, kWeightTol * weight);
  EXPECT_NEAR(sum.head<2>().norm(), 0, kWeightTol * weight);
}

TEST(SoftPadsTest, AboveTheFrictionLimitTheProductStays) {
  Grasp g = GraspProductI(2 * FrictionLimitForce());
  Wait(g, 0.2);
  const double z0 = Height(g);
  Wait(g, 1.0);
  std::cout << "[measured] drift over 1 s at 2x the limit: " << (Height(g) - z0) * 1000 << " mm\n";
  EXPECT_LT(std::fabs(Height(g) - z0), kHeldDrift_m);
}

TEST(SoftPadsTest, BelowTheFrictionLimitTheProductSlipsAsCoulombPredicts) {
  // At a fraction k of the limit force, friction holds k m g and the product accelerates down at
  // (1 - k) g: it slides 0.5 (1 - k) g t^2 while the pads still touch it (72 mm of travel).
  // Grasp firmly first, so the product starts at rest in full contact, then weaken the grasp.
  constexpr double k = 0.4, t = 0.1;
  Grasp g = GraspProductI(2 * FrictionLimitForce());
  Wait(g, 0.3);
  GripperCommand weak;
  weak.mode = GripperCommand::Mode::kForce;
  weak.force_n = k * FrictionLimitForce();
  ASSERT_TRUE(g.backend->SendGripperCommand(weak).ok());
  const World& w = g.backend->world();
  const int dof = w.model()->jnt_dofadr[w.model()->body_jntadr[g.body]];
  const double z0 = Height(g), v0 = w.data()->qvel[dof + 2];
  Wait(g, t);
  const double slip = z0 - Height(g);
  const double expected = -v0 * t + 0.5 * (1 - k) * 9.81 * t * t;
  std::cout << "[measured] slip over " << t << " s at " << k << "x the limit: " << slip * 1000
            << " mm (Coulomb: " << expected * 1000 << " mm)\n";
  EXPECT_GT(slip, kSlipMin_m);
  EXPECT_NEAR(slip, expected, kSlipTol * expected);
}

TEST(SoftPadsTest, TaxelsAddUpToTheNormalForce) {
  Grasp g = GraspProductI(3 * FrictionLimitForce());
  Wait(g, 0.3);
  auto r = g.backend->ReadGripper();
  ASSERT_TRUE(r.ok());
  const BackendInfo& info = g.backend->Info();
  const double area = info.taxel_pitch_m * info.taxel_pitch_m;
  for (const PadReading& pad : r.value().pads) {
    ASSERT_EQ(pad.taxel_pressure_pa.size(), static_cast<size_t>(info.taxel_rows * info.taxel_cols));
    double total = 0;
    for (float p : pad.taxel_pressure_pa) total += p * area;
    EXPECT_NEAR(total, pad.normal_force_n, 0.02 * pad.normal_force_n);
  }
  EXPECT_NEAR(r.value().opening_m, 0.045, 0.002);  // the pads rest on the 45 mm product
}

}  // namespace
}  // namespace restock

namespace restock {
namespace {

constexpr double kComOffset_m = 0.04;    // gripped 4 cm from the centre of mass
constexpr double kHeldTurn_deg = 2.0;    // holding: turns less than this in 1 s
constexpr double kTurned_deg = 10.0;     // slipping: turns more than this in 1 s

// Product I lying on its side (its 120 mm length along world x, 45 mm across the pads), its centre
// of mass `offset_m` beyond the pad centres along x, so gravity twists it about the pads' normal
// (y). A quarter turn about y takes the product's z (its length) to world x; its centre of mass
// sits half its length along that axis from its base-centre origin.
Grasp GripOffCentre(double firm_force_n, double offset_m) {
  return GraspProductIAt(
      [offset_m](const Vec3& tcp, const ProductSpec& spec) {
        return Vec3(tcp + Vec3(offset_m - spec.bounds.center().z(), 0, 0));
      },
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY())), firm_force_n, 15);
}

// The product's rotation about world y since `R0`, in degrees.
double TurnDeg(const Grasp& g, const Eigen::Matrix3d& R0) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(g.backend->world().data()->xmat + 9 * g.body);
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(R) * R0.transpose());
  return std::fabs(turn.angle() * turn.axis().y()) * 180 / M_PI;
}

double TurnUnder(double force_n, double offset_m = kComOffset_m) {
  Grasp g = GripOffCentre(30.0, offset_m);
  const Eigen::Matrix3d R0 =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(g.backend->world().data()->xmat + 9 * g.body);
  GripperCommand test;
  test.mode = GripperCommand::Mode::kForce;
  test.force_n = force_n;
  EXPECT_TRUE(g.backend->SendGripperCommand(test).ok());
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(g.backend->WaitForNextCycle().ok());
  return TurnDeg(g, R0);
}

// Per pad the load is half the weight and half the gravity moment about the grasp axis.
struct PadLoad {
  double ft = 0, tau = 0, mu = 0;
};
PadLoad OffsetLoad(double offset_m = kComOffset_m) {
  const Scenario s = LoadScenario(testing::DataFile("grasp.yaml"), DefaultWorldPaths().assets_dir);
  const ProductSpec& spec = SpecOf(s.tray.at(0), s.catalogs);
  const double weight = spec.mass_kg * 9.81;
  return {weight / 2, weight * offset_m / 2, spec.friction};
}

TEST(PadContactLawTest, TheTorsionalLimitGrowsAsTheSoftContactLawSays) {
  const PadContactLaw law;
  // 2 xi nu mu a f_n with a = delta f_n^gamma: the limit at 20 N over the limit at 2 N.
  const double ratio = (20 * PadContactRadius(law, 20)) / (2 * PadContactRadius(law, 2));
  EXPECT_NEAR(ratio, std::pow(10.0, 1 + law.gamma), 1e-9);
  EXPECT_NEAR(PadContactRadius(law, 1.0), law.delta_m, 1e-15);
}

TEST(PadContactLawTest, AnOffCentreGripTurnsAtTheTranslationalMinimumAndHoldsAtTheLimitSurfaceForce) {
  const PadLoad load = OffsetLoad();
  const double translational = load.ft / load.mu;
  // The LS force of the true load (core/control/limit_surface.h), with the controller's margin.
  SoftPadModel pad;
  pad.mu = load.mu;
  const LimitSurface ls(4);
  const double ls_force = MinimumNormalForce(ls, pad, load.ft, load.tau).value().normal_force_n;
  const double turned = TurnUnder(translational);
  const double held = TurnUnder(1.1 * ls_force);
  std::cout << "[measured] per pad f_t " << load.ft << " N, tau " << load.tau << " N m; f_t/mu " << translational
            << " N turns " << turned << " deg; 1.1 x LS " << 1.1 * ls_force << " N turns " << held << " deg in 1 s\n";
  EXPECT_GT(turned, kTurned_deg);
  EXPECT_LT(held, kHeldTurn_deg);
}

// The least force that holds a load in MuJoCo's elliptic cone with the law's torsional friction:
// (f_t / (mu f))^2 + (tau / (mu_t(f) f))^2 = 1, mu_t(f) = 2 xi nu mu delta f^gamma (bisection).
double EllipseOnsetForce(const PadLoad& load, const PadContactLaw& law) {
  auto inside = [&](double f) {
    const double mu_t = 2 * law.xi_nu * load.mu * PadContactRadius(law, f);
    return std::pow(load.ft / (load.mu * f), 2) + std::pow(load.tau / (mu_t * f), 2) <= 1;
  };
  double lo = 1e-3, hi = 1e3;
  for (int k = 0; k < 100; ++k) (inside(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  return hi;
}

TEST(PadContactLawTest, TheOnsetOfTurningFollowsThePowerLawAtTwoLoads) {
  // At 2 cm and 6 cm the onset forces differ by (3)^(1 / (1 + gamma)), not 3 as with a constant
  // torsional friction; a constant 3 mm would hold the 2 cm grip at 0.9 x the law's onset.
  constexpr double kBand = 0.10;
  const PadContactLaw law;
  for (double offset : {0.02, 0.06}) {
    const PadLoad load = OffsetLoad(offset);
    const double onset = EllipseOnsetForce(load, law);
    const double below = TurnUnder((1 - kBand) * onset, offset), above = TurnUnder((1 + kBand) * onset, offset);
    std::cout << "[measured] offset " << offset * 100 << " cm: onset " << onset << " N; at -10% turns " << below
              << " deg, at +10% " << above << " deg in 1 s\n";
    EXPECT_GT(below, kTurned_deg) << "offset " << offset;
    EXPECT_LT(above, kHeldTurn_deg) << "offset " << offset;
  }
  EXPECT_GT((1 - kBand) * EllipseOnsetForce(OffsetLoad(0.02), law) * 0.003, OffsetLoad(0.02).tau);
}

}  // namespace
}  // namespace restock
