#include "core/control/slip_observer.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

namespace restock {

SlipObserver::SlipObserver(const SlipObserverConfig& config, double period_s) : config_(config), period_s_(period_s) {
  if (!(period_s > 0) || config.substeps < 1 || !(config.inertia_kgm2 > 0) || !(config.sigma0_nm_per_rad > 0) ||
      !(config.beta_nms_per_rad >= 0) || !(config.mass_kg >= 0) || !(config.min_limit_nm > 0))
    ThrowInvalid("slip observer: period " + std::to_string(period_s) + " s, substeps " +
                 std::to_string(config.substeps) + ", I_o " + std::to_string(config.inertia_kgm2) + ", sigma0 " +
                 std::to_string(config.sigma0_nm_per_rad) + " must be positive");
  inertia_ = config.inertia_kgm2;
  limit_ = {config.min_limit_nm, config.min_limit_nm};
}

void SlipObserver::Reset(const GeneralizedLoad& load) {
  const double s0 = config_.sigma0_nm_per_rad;
  x_ = Eigen::Vector3d(0, load.load_nm[0] / s0, load.load_nm[1] / s0);
  P_ = Eigen::Vector3d(config_.q_velocity, config_.q_bristle, config_.q_bristle).asDiagonal() * period_s_;
  input_ = load.load_nm[0] + load.load_nm[1];
  for (int i = 0; i < 2; ++i) limit_[i] = std::max(config_.min_limit_nm, load.limit_nm[i]);
  inertia_ = config_.inertia_kgm2 + config_.mass_kg * load.cor_m * load.cor_m;
}

Eigen::Vector3d SlipObserver::Propagate(Eigen::Vector3d x) const {
  // Symplectic substeps: the velocity first, then each bristle exactly for that velocity (its
  // equation is linear in z: it relaxes towards g sign(w) / sigma0 at rate sigma0 |w| / g), which
  // stays stable however fast the pads slide.
  const double s0 = config_.sigma0_nm_per_rad, b = config_.beta_nms_per_rad;
  const double h = period_s_ / config_.substeps;
  for (int s = 0; s < config_.substeps; ++s) {
    x[0] += h * (input_ - 2 * b * x[0] - s0 * (x[1] + x[2])) / inertia_;
    for (int i = 0; i < 2; ++i) {
      const double rate = s0 * std::fabs(x[0]) / limit_[i];
      if (rate * h < 1e-12) {
        x[1 + i] += h * x[0];
      } else {
        const double settled = x[0] / rate;
        x[1 + i] = settled + (x[1 + i] - settled) * std::exp(-rate * h);
      }
    }
  }
  return x;
}

Expected<SlipEstimate> SlipObserver::Step(const GeneralizedLoad& load) {
  for (double v : {load.load_nm[0], load.load_nm[1], load.limit_nm[0], load.limit_nm[1], load.cor_m})
    if (!std::isfinite(v))
      return MakeError(ErrorCode::kInvalidArgument, "slip observer: generalised load, limit or COR is not finite (" +
                                                        std::to_string(v) + ")");
  // Predict over one period with the input held since the last reading; the covariance through
  // the step map's Jacobian, by central differences.
  Eigen::Matrix3d Phi;
  for (int j = 0; j < 3; ++j) {
    const double eps = 1e-7 * std::max(1.0, std::fabs(x_[j]));
    Eigen::Vector3d a = x_, b = x_;
    a[j] += eps;
    b[j] -= eps;
    Phi.col(j) = (Propagate(a) - Propagate(b)) / (2 * eps);
  }
  x_ = Propagate(x_);
  const Eigen::Vector3d q(config_.q_velocity, config_.q_bristle, config_.q_bristle);
  P_ = Phi * P_ * Phi.transpose() + Eigen::Matrix3d(q.asDiagonal()) * period_s_;

  // Correct with both pads' generalised loads.
  const double s0 = config_.sigma0_nm_per_rad, b = config_.beta_nms_per_rad;
  Eigen::Matrix<double, 2, 3> H;
  H << b, s0, 0, b, 0, s0;
  const Eigen::Vector2d y(load.load_nm[0], load.load_nm[1]);
  const Eigen::Vector2d innovation = y - H * x_;
  const Eigen::Matrix2d S = H * P_ * H.transpose() + Eigen::Matrix2d::Identity() * config_.r_load_nm2;
  const Eigen::Matrix<double, 3, 2> K = P_ * H.transpose() * S.inverse();
  x_ += K * innovation;
  P_ = (Eigen::Matrix3d::Identity() - K * H) * P_;
  P_ = 0.5 * (P_ + P_.transpose());  // keep it symmetric against round-off
  if (!P_.allFinite() || !x_.allFinite())
    return MakeError(ErrorCode::kInternal, "slip observer: the filter diverged (non-finite state or covariance)");

  // The next period's model: input, limits and inertia about the current COR.
  input_ = y.sum();
  for (int i = 0; i < 2; ++i) limit_[i] = std::max(config_.min_limit_nm, load.limit_nm[i]);
  inertia_ = config_.inertia_kgm2 + config_.mass_kg * load.cor_m * load.cor_m;
  SlipEstimate out;
  out.slip_velocity_rad_s = x_[0];
  for (int i = 0; i < 2; ++i) out.saturation = std::max(out.saturation, std::fabs(s0 * x_[1 + i]) / limit_[i]);
  out.residual_nm = {innovation[0], innovation[1]};
  return out;
}

}  // namespace restock
