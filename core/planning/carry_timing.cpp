#include "core/planning/carry_timing.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/common/expected.h"

namespace restock {
namespace {

// Bisection steps on the logarithm of the acceleration bounds' divisor (ours: 6 steps of
// [1, max_slowdown^2] leave the bounds within 3.5% of the loosest that holds at max_slowdown 3).
constexpr int kBoundBisections = 6;
// Bisection steps on the logarithm of a uniform slowdown (ours: 0.1% of max_slowdown 3).
constexpr int kSlowdownBisections = 10;
// The step a uniform slowdown takes when its own samples ask more than the bisection's did (ours).
constexpr double kUniformStep = 1.01;

// The rotation vector of R (its axis times its angle).
Vec3 RotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// The frame's motion at one moment of the unslowed trajectory; slowing by k divides the
// velocities by k and the accelerations by k^2.
struct CarrySample {
  Mat3 R_BT;
  Vec3 r_B;      // centre of mass from the TCP
  Vec3 a_com_B;  // centre-of-mass acceleration
  Vec3 w_B;      // angular velocity
  Vec3 alpha_B;  // angular acceleration
};

std::vector<CarrySample> SampleCarry(const SerialChain& chain, int tcp_frame, const QuinticTrajectory& trajectory,
                                     const HeldLoad& load, double period_s) {
  const double h = 0.002;  // central differences over 2 ms (within 1% of a swing's closed form: the tests)
  VecX q, qd, qdd;
  auto pose = [&](double t) {
    Evaluate(trajectory, t, q, qd, qdd);
    return ForwardKinematics(chain, q, tcp_frame);
  };
  std::vector<CarrySample> out;
  const double T = trajectory.duration();
  const int n = std::max(1, static_cast<int>(std::ceil(T / period_s)));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(T, i * period_s);
    const Pose X0 = pose(t - h), X1 = pose(t), X2 = pose(t + h);  // Evaluate clamps at the ends
    const Vec3 c0 = X0 * load.com_T, c1 = X1 * load.com_T, c2 = X2 * load.com_T;
    const Vec3 w_minus = RotationVector(X1.linear() * X0.linear().transpose()) / h;
    const Vec3 w_plus = RotationVector(X2.linear() * X1.linear().transpose()) / h;
    out.push_back({X1.linear(), c1 - X1.translation(), (c2 - 2 * c1 + c0) / (h * h), 0.5 * (w_minus + w_plus),
                   (w_plus - w_minus) / h});
  }
  return out;
}

// The least squeeze that holds the product at one sample slowed by k.
double NeedAt(const CarrySample& s, const HeldLoad& load, const LimitSurface& ls, double k) {
  const Mat3 I_B = s.R_BT * load.inertia_T * s.R_BT.transpose();
  const Vec3 w = s.w_B / k, alpha = s.alpha_B / (k * k);
  const Vec3 F_B = load.mass_kg * (s.a_com_B / (k * k) - load.gravity_B);   // the hand's force on it
  const Vec3 M_B = I_B * alpha + w.cross(I_B * w) + s.r_B.cross(F_B);       // its moment about the TCP
  return PadNormalForceNeed(load, ls, s.R_BT.transpose() * F_B, s.R_BT.transpose() * M_B);
}

double MaxNeed(const std::vector<CarrySample>& samples, const HeldLoad& load, const LimitSurface& ls, double k) {
  double worst = 0;
  for (const CarrySample& s : samples) worst = std::max(worst, NeedAt(s, load, ls, k));
  return worst;
}

void CheckLoad(const HeldLoad& load) {
  if (!(load.mass_kg > 0) || !(load.grasp_width_m > 0) || !load.com_T.allFinite() || !load.inertia_T.allFinite())
    ThrowInvalid("carry timing: the held load needs a positive mass and grasp width and finite inertia (mass " +
                 std::to_string(load.mass_kg) + " kg, width " + std::to_string(load.grasp_width_m) + " m)");
}

}  // namespace

Expected<HeldLoad> HeldLoadOf(const ProductSpec& product, const TaskPlan& plan) {
  return HeldLoadOf(product, plan.carried, plan.grasp.across_m);
}

Expected<HeldLoad> HeldLoadOf(const ProductSpec& product, const CollisionShape& carried, double grasp_width_m) {
  if (!(product.mass_kg > 0) || !(grasp_width_m > 0))
    return MakeError(ErrorCode::kInvalidArgument, "held load of '" + product.label + "': mass " +
                                                      std::to_string(product.mass_kg) + " kg, grasp width " +
                                                      std::to_string(grasp_width_m) + " m (both must be positive)");
  HeldLoad load;
  load.mass_kg = product.mass_kg;
  load.com_T = carried.X_FS.translation();
  const Vec3 s = product.bounds.sizes();
  const Vec3 I_O = product.mass_kg / 12 * Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                                               s.x() * s.x() + s.y() * s.y());
  const Mat3 R_TO = carried.X_FS.linear();
  load.inertia_T = R_TO * I_O.asDiagonal() * R_TO.transpose();
  load.grasp_width_m = grasp_width_m;
  load.pad.mu = product.friction;
  return load;
}

double CarryNormalForceNeed(const SerialChain& chain, int tcp_frame, const QuinticTrajectory& trajectory,
                            const HeldLoad& load, const LimitSurface& ls, double slowdown) {
  CheckLoad(load);
  if (!(slowdown >= 1)) ThrowInvalid("carry timing: slowdown " + std::to_string(slowdown) + " is below 1");
  return MaxNeed(SampleCarry(chain, tcp_frame, trajectory, load, CarryTimingConfig{}.sample_period_s), load, ls, slowdown);
}

PathConstraintFn HeldAccelerationBounds(const SerialChain& chain, int tcp_frame, const PathGrid& grid,
                                        const HeldLoad& load, double max_linear_m_s2, double max_angular_rad_s2) {
  CheckLoad(load);
  if (!(max_linear_m_s2 > 0) || !(max_angular_rad_s2 > 0))
    ThrowInvalid("carry timing: acceleration bounds must be positive");
  // Per point: the centre of mass and the hand's rotation rate per unit of path (by s), and
  // their derivatives by s; the motion's acceleration is then d1 s'' + d2 s'^2.
  struct Rates {
    std::vector<Vec3> c1, c2, w1, w2;
  };
  auto rates = std::make_shared<Rates>();
  const size_t n = grid.size();
  std::vector<Pose> X(n);
  for (size_t i = 0; i < n; ++i) X[i] = ForwardKinematics(chain, grid.q[i], tcp_frame);
  const double h = grid.step;
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i > 0 ? i - 1 : 0, b = std::min(n - 1, i + 1);
    const double span = (b - a) * h;
    rates->c1.push_back(span > 0 ? Vec3((X[b] * load.com_T - X[a] * load.com_T) / span) : Vec3::Zero());
    rates->w1.push_back(span > 0 ? Vec3(RotationVector(X[b].linear() * X[a].linear().transpose()) / span) : Vec3::Zero());
  }
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i > 0 ? i - 1 : 0, b = std::min(n - 1, i + 1);
    const double span = (b - a) * h;
    rates->c2.push_back(span > 0 ? Vec3((rates->c1[b] - rates->c1[a]) / span) : Vec3::Zero());
    rates->w2.push_back(span > 0 ? Vec3((rates->w1[b] - rates->w1[a]) / span) : Vec3::Zero());
  }
  return [rates, max_linear_m_s2, max_angular_rad_s2](const PathGrid&, size_t i, std::vector<PathConstraint>& out) {
    for (int k = 0; k < 3; ++k) {
      out.push_back({rates->c1[i][k], rates->c2[i][k], -max_linear_m_s2, max_linear_m_s2});
      out.push_back({rates->w1[i][k], rates->w2[i][k], -max_angular_rad_s2, max_angular_rad_s2});
    }
  };
}

Expected<QuinticTrajectory> TimeCarry(const SerialChain& chain, int tcp_frame, const QuinticTrajectory& geometry,
                                      const MotionLimits& limits, const HeldLoad& load, const LimitSurface& ls,
                                      const CarryTimingConfig& config) {
  CheckLoad(load);
  if (!(config.max_slowdown >= 1) || !(config.sample_period_s > 0))
    ThrowInvalid("carry timing: the largest slowdown must be at least 1 and the sample period positive");
  auto unbounded = TimeOptimalTrajectory(geometry, limits);
  if (!unbounded.ok()) return unbounded.error();
  const double allowed = config.usable_fraction * config.max_normal_force_n;
  const std::vector<CarrySample> samples =
      SampleCarry(chain, tcp_frame, unbounded.value(), load, config.sample_period_s);
  if (MaxNeed(samples, load, ls, 1) <= allowed) return unbounded;
  const QuinticTrajectory slowest = Slowed(unbounded.value(), config.max_slowdown);
  if (MaxNeed(samples, load, ls, 1e6) > allowed) return slowest;  // the weight alone
  // The peaks the unbounded timing reaches, which the bounds then lower.
  double linear = 0, angular = 0;
  for (const CarrySample& s : samples) {
    linear = std::max(linear, s.a_com_B.cwiseAbs().maxCoeff());
    angular = std::max(angular, s.alpha_B.cwiseAbs().maxCoeff());
  }
  linear = std::max(linear, 1e-3), angular = std::max(angular, 1e-3);
  const PathGrid grid = GridOfPath(geometry);
  auto bounded = [&](double f) -> Expected<QuinticTrajectory> {
    return TimeGrid(geometry, grid, limits, HeldAccelerationBounds(chain, tcp_frame, grid, load, linear / f, angular / f));
  };
  auto holds = [&](const QuinticTrajectory& t) {
    return CarryNormalForceNeed(chain, tcp_frame, t, load, ls, 1) <= allowed;
  };
  // The least uniform slowdown that holds (the need of a slowed trajectory follows from the same
  // samples), by bisection on its logarithm.
  double lo = 0, hi = std::log(config.max_slowdown);
  for (int k = 0; k < kSlowdownBisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (MaxNeed(samples, load, ls, std::exp(mid)) <= allowed ? hi : lo) = mid;
  }
  // Samples of the slowed trajectory fall elsewhere on its peaks: confirm, a step further if not.
  double uniform = std::exp(hi);
  while (uniform < config.max_slowdown && !holds(Slowed(unbounded.value(), uniform)))
    uniform = std::min(config.max_slowdown, uniform * kUniformStep);
  QuinticTrajectory best = Slowed(unbounded.value(), uniform);
  // Bounded accelerations keep the speed where only the acceleration asks too much: the loosest
  // bounds that hold, by bisection on the logarithm of their divisor between 1 (does not hold) and
  // max_slowdown^2 (accelerations scale with the square of a uniform slowdown).
  lo = 0, hi = 2 * std::log(config.max_slowdown);
  for (int k = 0; k < kBoundBisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    auto t = bounded(std::exp(mid));
    if (t.ok() && holds(t.value())) {
      hi = mid;
      if (t.value().duration() < best.duration()) best = std::move(t.value());
    } else {
      lo = mid;
    }
  }
  return best;
}

}  // namespace restock
