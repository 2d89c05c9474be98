#include "core/control/reactive_motion.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace restock {

ReactiveMotionController::ReactiveMotionController(const SerialChain& chain, const std::array<int, 4>& sensor_frames,
                                                   const ReactiveMotionConfig& config, double period_s)
    : chain_(chain), frames_(sensor_frames), config_(config), period_s_(period_s) {
  for (int i = 0; i < 4; ++i) {
    if (sensor_frames[i] < 0 || sensor_frames[i] >= static_cast<int>(chain.frames.size()))
      ThrowInvalid("reactive control: sensor " + std::to_string(i + 1) + " frame index " +
                   std::to_string(sensor_frames[i]) + " is not a frame of the chain");
    const ProximityTrigger& t = config.triggers[i];
    if (!(t.on_m > 0 && t.on_m < t.off_m))
      ThrowInvalid("reactive control: sensor " + std::to_string(i + 1) + " thresholds d_m = " +
                   std::to_string(t.on_m) + " m, d_M = " + std::to_string(t.off_m) + " m need 0 < d_m < d_M");
  }
  if (!(config.alpha_nm > 0) || !(config.beta_rad_per_nm > 0) || !(config.cutoff_hz > 0) ||
      !(config.release_cutoff_hz > 0) || !(period_s > 0) || !(config.max_push_speed_m_s > 0) ||
      !(config.hand_reach_m >= 0) || !(config.min_distance_m > 0))
    ThrowInvalid("reactive control: alpha, beta, cutoff_hz, release_cutoff_hz, max_push_speed_m_s, the floor "
                 "distance and the period must be positive and hand_reach_m not negative");
  // Discrete first-order low-pass: y += (1 - exp(-2 pi f_c T)) (x - y).
  smoothing_ = 1 - std::exp(-2 * M_PI * config.cutoff_hz * period_s);
  release_smoothing_ = 1 - std::exp(-2 * M_PI * config.release_cutoff_hz * period_s);
  Reset();
}

void ReactiveMotionController::Reset() {
  active_ = {};
  held_periods_ = {};
  filtered_ = VecX::Zero(chain_.dof());
}

Status ReactiveMotionController::CheckNotStuck(int i, const VecX& q, const ProximityReading& reading) {
  // Out of range reads the same constant legitimately; only a repeated in-range value counts.
  if (!reading.in_range[i]) {
    held_periods_[i] = 0;
    return Status::Ok();
  }
  const Vec3 p_B = ForwardKinematics(chain_, q, frames_[i]).translation();
  if (held_periods_[i] == 0 || reading.distance_m[i] != held_m_[i]) {
    held_m_[i] = reading.distance_m[i];
    held_periods_[i] = 1;
    held_from_B_[i] = p_B;
    return Status::Ok();
  }
  ++held_periods_[i];
  const double moved = (p_B - held_from_B_[i]).norm();
  if (held_periods_[i] >= config_.stuck_periods && moved >= config_.stuck_motion_m)
    return MakeError(ErrorCode::kInvalidArgument,
                     "reactive control: proximity sensor " + std::to_string(i + 1) + " is stuck: it read " +
                         std::to_string(held_m_[i]) + " m for " + std::to_string(held_periods_[i]) +
                         " periods while it moved " + std::to_string(static_cast<int>(1000 * moved)) + " mm");
  return Status::Ok();
}

double ReactiveMotionController::SpeedScale(const VecX& q, const VecX& step) const {
  if (step.squaredNorm() == 0) return 1;
  // The fastest point of the hand: a sensor's own motion plus the turn times the reach beyond it.
  double fastest = 0;
  for (int i = 0; i < 4; ++i) {
    const Jacobian6 J = FrameJacobian(chain_, q, frames_[i]);
    const double moved = (J.topRows<3>() * step).norm() + config_.hand_reach_m * (J.bottomRows<3>() * step).norm();
    fastest = std::max(fastest, moved / period_s_);
  }
  return fastest > config_.max_push_speed_m_s ? config_.max_push_speed_m_s / fastest : 1;
}

Expected<ReactiveMotionOutput> ReactiveMotionController::Step(const VecX& q, const ProximityReading& reading,
                                                             bool repel) {
  if (q.size() != chain_.dof() || !q.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "reactive control: joint state has " + std::to_string(q.size()) +
                                                      " entries or a non-finite one (the chain has " +
                                                      std::to_string(chain_.dof()) + ")");
  ReactiveMotionOutput out;
  out.raw_delta_q = VecX::Zero(chain_.dof());
  for (int i = 0; i < 4; ++i) {
    if (std::isnan(reading.distance_m[i]))
      return MakeError(ErrorCode::kInvalidArgument, "reactive control: proximity sensor " + std::to_string(i + 1) +
                                                        " reads nothing (NaN)");
    if (Status s = CheckNotStuck(i, q, reading); !s.ok()) return s.error();
    const double d = reading.in_range[i] ? reading.distance_m[i] : HUGE_VAL;
    // Eq. 3: the trigger with hysteresis.
    if (!active_[i] && d < config_.triggers[i].on_m) active_[i] = true;
    else if (active_[i] && d > config_.triggers[i].off_m) active_[i] = false;
    out.active[i] = active_[i];
    out.force_B[i] = Vec3::Zero();
    if (!active_[i] || !repel) continue;
    // Eq. 4 in the sensor frame, rotated into the base frame; eq. 5 through the linear Jacobian.
    const Vec3 f_S(0, 0, -config_.alpha_nm / std::max(d, config_.min_distance_m));
    const Pose X_BS = ForwardKinematics(chain_, q, frames_[i]);
    out.force_B[i] = X_BS.rotation() * f_S;
    const Jacobian6 J = FrameJacobian(chain_, q, frames_[i]);
    out.raw_delta_q += config_.beta_rad_per_nm * J.topRows<3>().transpose() * out.force_B[i];
  }
  // Per joint: towards a larger or reversed push at the cut-off, back towards the plan (or a
  // smaller push) at the release cut-off.
  VecX step(filtered_.size());
  for (int j = 0; j < filtered_.size(); ++j) {
    const double target = out.raw_delta_q[j], y = filtered_[j];
    const bool grows = target * y < 0 || std::fabs(target) > std::fabs(y);
    step[j] = (grows ? smoothing_ : release_smoothing_) * (target - y);
  }
  filtered_ += step * SpeedScale(q, step);
  out.delta_q = filtered_;
  return out;
}

}  // namespace restock
