#include "core/control/executor.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <sstream>

namespace restock {

const char* ToString(ExecutionStop stop) {
  switch (stop) {
    case ExecutionStop::kCompleted: return "completed";
    case ExecutionStop::kLinkLost: return "link_lost";
    case ExecutionStop::kCommandRejected: return "command_rejected";
    case ExecutionStop::kTrackingError: return "tracking_error";
    case ExecutionStop::kNoContact: return "no_contact";
    case ExecutionStop::kGraspLost: return "grasp_lost";
    case ExecutionStop::kBadReading: return "bad_reading";
  }
  return "?";
}

namespace {

VecX ToVec(const std::vector<double>& v) { return Eigen::Map<const VecX>(v.data(), static_cast<long>(v.size())); }
std::vector<double> ToStd(const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// The chain frames of the backend's four proximity sensors.
std::array<int, 4> SensorFrames(const SerialChain& chain, const BackendInfo& info) {
  if (info.proximity.size() != 4)
    ThrowInvalid("executor: reactive control needs 4 proximity sensors, the backend has " +
                 std::to_string(info.proximity.size()));
  std::array<int, 4> frames{};
  for (int i = 0; i < 4; ++i) {
    auto f = chain.FrameIndex(info.proximity[i].frame);
    if (!f.ok()) ThrowInvalid("executor: proximity sensor " + info.proximity[i].name + ": " + f.error().message);
    frames[i] = f.value();
  }
  return frames;
}

// One execution: the loop state kept together so each step is a short member function.
class Execution {
 public:
  Execution(RobotBackend& backend, const SerialChain& chain, const ExecutorConfig& config, const CycleHook& hook)
      : backend_(backend), chain_(chain), config_(config), hook_(hook), period_(backend.Info().command_period_s) {
    if (config.reactive)
      reactive_.emplace(chain, SensorFrames(chain, backend.Info()), config.reactive_motion, period_);
    result_.max_tracking_error_rad = VecX::Zero(chain.dof());
  }

  ExecutionResult Run(const TaskPlan& plan, const TimedTaskPlan& timed);

 private:
  enum class Gripper { kOpen, kClosing, kForce };
  bool Start(const VecX& q0);
  bool Cycle(const VecX& q_planned, int phase, const char* action);
  bool CloseOnProduct(const VecX& q_hold, int phase);
  bool Hold(const VecX& q_hold, int phase, const char* action, double seconds);
  bool ArmCommand(const VecX& q_planned, const VecX& q_measured, ExecutionSample& s);
  bool GripperStep(const GripperReading& g, ExecutionSample& s);
  bool Stop(ExecutionStop why, const std::string& message);
  VecX TrackingError(const JointState& js) const;
  bool CheckTracking(const JointState& js);
  void RememberSetPoint(double stamp_s, const std::vector<double>& q);

  RobotBackend& backend_;
  const SerialChain& chain_;
  const ExecutorConfig& config_;
  const CycleHook& hook_;
  const double period_;
  std::optional<ReactiveMotionController> reactive_;
  bool repel_ = true;  // the reactive layer may push the arm (not while it closes in on the product)
  GripperReading last_gripper_;  // the last cycle's reading
  std::unique_ptr<GraspForceController> grasp_;
  std::unique_ptr<const GraspForceController> grasp_prototype_;  // built before the first cycle
  Gripper gripper_ = Gripper::kOpen;
  double closing_target_m_ = 0, contact_opening_m_ = 0;
  std::vector<double> last_command_;
  std::vector<double> last_step_;  // the last set point's change, for the acceleration limit
  struct SentSetPoint {
    double stamp_s;  // the reading's stamp when it was sent
    VecX q;
  };
  std::deque<SentSetPoint> sent_;  // oldest first, as far back as the backend's command delay
  double t0_ = 0;
  ExecutionResult result_;
};

bool Execution::Stop(ExecutionStop why, const std::string& message) {
  result_.stop = why;
  result_.message = message;
  // Hold the last accepted set point (a lost link cannot take it; nothing is opened).
  if (why != ExecutionStop::kLinkLost && !last_command_.empty()) (void)backend_.SendJointCommand({last_command_});
  return false;
}

bool Execution::Start(const VecX& q0) {
  auto js = backend_.ReadJointState();
  if (!js.ok()) return Stop(ExecutionStop::kLinkLost, js.error().message);
  t0_ = js.value().stamp_s;
  const VecX q = ToVec(js.value().position_rad);
  if (q.size() != chain_.dof() || !q.allFinite())
    return Stop(ExecutionStop::kBadReading, "joint state has a wrong size or a non-finite value");
  const double off = (q - q0).cwiseAbs().maxCoeff();
  if (off > config_.max_tracking_error_rad) {
    std::ostringstream m;
    m << "the arm is " << off << " rad from the plan's start (bound " << config_.max_tracking_error_rad << ")";
    return Stop(ExecutionStop::kTrackingError, m.str());
  }
  last_command_ = ToStd(q);
  last_step_.assign(q.size(), 0.0);
  RememberSetPoint(t0_, last_command_);
  GripperCommand open;
  open.opening_m = backend_.Info().gripper_max_opening_m;
  if (Status s = backend_.SendGripperCommand(open); !s.ok())
    return Stop(s.error().code == ErrorCode::kLinkLost ? ExecutionStop::kLinkLost : ExecutionStop::kCommandRejected,
                s.error().message);
  return true;
}

// q_d + delta_q, then clamped into the limits and rate-limited against the last set point.
bool Execution::ArmCommand(const VecX& q_planned, const VecX& q_measured, ExecutionSample& s) {
  s.delta_q = VecX::Zero(chain_.dof());
  if (reactive_) {
    auto prox = backend_.ReadProximity();
    if (!prox.ok()) return Stop(ExecutionStop::kLinkLost, prox.error().message);
    auto out = reactive_->Step(q_measured, prox.value(), repel_);
    if (!out.ok()) return Stop(ExecutionStop::kBadReading, out.error().message);
    s.delta_q = out.value().delta_q;
    s.proximity_m = prox.value().distance_m;
    s.trigger = out.value().active;
  }
  const BackendInfo& info = backend_.Info();
  VecX q = q_planned + s.delta_q;
  for (int i = 0; i < q.size(); ++i) {
    const JointInfo& j = info.joints[i];
    const double max_step = config_.speed_fraction * j.max_velocity_rad_s * period_;
    const double max_change = j.max_velocity_rad_s / config_.time_to_full_speed_s * period_ * period_;
    q[i] = std::clamp(q[i], j.lower_rad + config_.limit_margin_rad, j.upper_rad - config_.limit_margin_rad);
    const double step = std::clamp(std::clamp(q[i] - last_command_[i], last_step_[i] - max_change,
                                              last_step_[i] + max_change), -max_step, max_step);
    q[i] = std::clamp(last_command_[i] + step, j.lower_rad, j.upper_rad);
  }
  s.q_command = q;
  if (Status st = backend_.SendJointCommand({ToStd(q)}); !st.ok())
    return Stop(st.error().code == ErrorCode::kLinkLost ? ExecutionStop::kLinkLost : ExecutionStop::kCommandRejected,
                st.error().message);
  for (int i = 0; i < q.size(); ++i) last_step_[i] = q[i] - last_command_[i];
  last_command_ = ToStd(q);
  RememberSetPoint(backend_.Now(), last_command_);
  return true;
}

void Execution::RememberSetPoint(double stamp_s, const std::vector<double>& q) {
  // Within one cycle the backend holds only the last set point sent.
  if (!sent_.empty() && sent_.back().stamp_s == stamp_s) sent_.pop_back();
  sent_.push_back({stamp_s, ToVec(q)});
  // Keep the window a reading can still show, and the newest set point before it.
  const double oldest = stamp_s - backend_.CommandDelayS() - period_ / 2;
  while (sent_.size() > 1 && sent_[1].stamp_s < oldest) sent_.pop_front();
}

// A reading stamped t shows one of the set points sent in [t - delay, t - period]; its error is to
// the nearest of them (in-process, exactly the previous one). With none that old yet, the set point
// held before them.
VecX Execution::TrackingError(const JointState& js) const {
  const VecX q = ToVec(js.position_rad);
  const double eps = period_ / 2;
  const double newest = js.stamp_s - period_ + eps, oldest = js.stamp_s - backend_.CommandDelayS() - eps;
  const SentSetPoint* held = &sent_.front();
  const SentSetPoint* best = nullptr;
  double best_err = HUGE_VAL;
  for (const SentSetPoint& p : sent_) {
    if (p.stamp_s > newest) break;
    if (p.stamp_s < oldest) {
      held = &p;
      continue;
    }
    const double e = (q - p.q).cwiseAbs().maxCoeff();
    if (e < best_err) best_err = e, best = &p;
  }
  return (q - (best ? best : held)->q).cwiseAbs();
}

bool Execution::CheckTracking(const JointState& js) {
  const VecX err = TrackingError(js);
  result_.max_tracking_error_rad = result_.max_tracking_error_rad.cwiseMax(err);
  int worst = 0;
  if (err.maxCoeff(&worst) > config_.max_tracking_error_rad) {
    std::ostringstream m;
    m << "joint " << backend_.Info().joints[worst].name << " is " << err[worst] << " rad off its set point (bound "
      << config_.max_tracking_error_rad << ", against the set points of the last " << backend_.CommandDelayS() * 1000
      << " ms)";
    return Stop(ExecutionStop::kTrackingError, m.str());
  }
  return true;
}

// The gripper's command for this cycle from its mode; detects contact and a lost grasp.
bool Execution::GripperStep(const GripperReading& g, ExecutionSample& s) {
  GripperCommand cmd;
  cmd.opening_m = backend_.Info().gripper_max_opening_m;
  if (gripper_ == Gripper::kClosing) {
    const bool touched = g.pads[0].normal_force_n > config_.contact_force_n &&
                         g.pads[1].normal_force_n > config_.contact_force_n;
    if (touched) {
      gripper_ = Gripper::kForce;
      contact_opening_m_ = g.opening_m;
      if (Status st = grasp_->Start(g); !st.ok()) return Stop(ExecutionStop::kBadReading, st.error().message);
    } else {
      closing_target_m_ = std::max(0.0, closing_target_m_ - config_.close_speed_m_s * period_);
      cmd.opening_m = closing_target_m_;
    }
  }
  if (gripper_ == Gripper::kForce) {
    if (g.opening_m < contact_opening_m_ - config_.grasp_lost_closing_m) {
      std::ostringstream m;
      m << "grasp lost: the fingers closed to " << g.opening_m * 1000 << " mm, past the product's "
        << contact_opening_m_ * 1000 << " mm";
      return Stop(ExecutionStop::kGraspLost, m.str());
    }
    auto out = grasp_->Step(g);
    if (!out.ok()) return Stop(ExecutionStop::kBadReading, out.error().message);
    cmd.mode = GripperCommand::Mode::kForce;
    cmd.force_n = out.value().command_n;
    s.grip_command_n = out.value().command_n;
    s.static_n = out.value().static_n;
    s.dynamic_n = out.value().dynamic_n;
    s.slip_velocity_rad_s = out.value().slip.slip_velocity_rad_s;
  }
  if (Status st = backend_.SendGripperCommand(cmd); !st.ok())
    return Stop(st.error().code == ErrorCode::kLinkLost ? ExecutionStop::kLinkLost : ExecutionStop::kCommandRejected,
                st.error().message);
  return true;
}

bool Execution::Cycle(const VecX& q_planned, int phase, const char* action) {
  ExecutionSample s;
  s.phase = phase;
  s.action = action;
  s.q_planned = q_planned;
  auto js = backend_.ReadJointState();
  if (!js.ok()) return Stop(ExecutionStop::kLinkLost, js.error().message);
  s.q_measured = ToVec(js.value().position_rad);
  if (s.q_measured.size() != chain_.dof() || !s.q_measured.allFinite())
    return Stop(ExecutionStop::kBadReading, "joint state has a wrong size or a non-finite value");
  if (!CheckTracking(js.value())) return false;
  auto g = backend_.ReadGripper();
  if (!g.ok()) return Stop(ExecutionStop::kLinkLost, g.error().message);
  s.opening_m = g.value().opening_m;
  last_gripper_ = g.value();
  for (int k = 0; k < 2; ++k) {
    s.normal_n[k] = g.value().pads[k].normal_force_n;
    s.tangential_n[k] = g.value().pads[k].tangential_force_n.norm();
    s.torsion_nm[k] = g.value().pads[k].torsional_moment_nm;
  }
  if (!ArmCommand(q_planned, s.q_measured, s) || !GripperStep(g.value(), s)) return false;
  auto t = backend_.WaitForNextCycle();
  if (!t.ok()) return Stop(ExecutionStop::kLinkLost, t.error().message);
  s.t_s = t.value() - t0_;
  result_.log.push_back(s);
  result_.last_phase = phase;
  if (hook_) hook_(result_.log.back());
  return true;
}

bool Execution::Hold(const VecX& q_hold, int phase, const char* action, double seconds) {
  const int cycles = static_cast<int>(std::ceil(seconds / period_));
  for (int k = 0; k < cycles; ++k)
    if (!Cycle(q_hold, phase, action)) return false;
  return true;
}

// Closes at a steady rate until both pads touch, then force control settles before the lift.
bool Execution::CloseOnProduct(const VecX& q_hold, int phase) {
  auto g = backend_.ReadGripper();
  if (!g.ok()) return Stop(ExecutionStop::kLinkLost, g.error().message);
  // A fresh controller from the one built before the motion began: its limit-surface table takes
  // tens of milliseconds, which a real-time loop cannot spend mid-motion.
  grasp_ = std::make_unique<GraspForceController>(*grasp_prototype_);
  gripper_ = Gripper::kClosing;
  repel_ = false;  // the squeeze is part of the grasp: the pads must close where the plan put them
  // From where the fingers are, but never beyond the gripper's range (a finger pushed open by the
  // product reads past it, and the backend refuses such a command).
  closing_target_m_ = std::clamp(g.value().opening_m, 0.0, backend_.Info().gripper_max_opening_m);
  const int max_cycles = static_cast<int>(std::ceil(closing_target_m_ / (config_.close_speed_m_s * period_))) + 25;
  for (int k = 0; k < max_cycles && gripper_ == Gripper::kClosing; ++k)
    if (!Cycle(q_hold, phase, "close")) return false;
  if (gripper_ != Gripper::kForce) {
    std::ostringstream m;
    m << "the gripper closed to " << result_.log.back().opening_m * 1000 << " mm without both pads touching";
    return Stop(ExecutionStop::kNoContact, m.str());
  }
  return Hold(q_hold, phase, "settle", config_.grasp_settle_s);
}

// Guarded placing: the load the pads carry along the direction each carried it as the placing
// move began (the weight, at rest there). It falls when the support takes the product and turns
// negative when the support pushes it up; a sideways drag leaves it.
class TouchdownWatch {
 public:
  // Whether the support has held the product off the pads for the last few cycles.
  bool Touched(const GripperReading& g, const ExecutorConfig& c) {
    if (cycles_ < kReferenceCycles) {
      for (int k = 0; k < 2; ++k) reference_[k] += g.pads[k].tangential_force_n / kReferenceCycles;
      ++cycles_;
      return false;
    }
    const double carried = reference_[0].norm() + reference_[1].norm();
    double along = 0;
    for (int k = 0; k < 2; ++k)
      if (reference_[k].norm() > 0) along += g.pads[k].tangential_force_n.dot(reference_[k].normalized());
    const bool off = carried - along > std::max(c.touchdown_min_n, c.touchdown_fraction * carried);
    held_off_ = off ? held_off_ + 1 : 0;
    return held_off_ >= kPersistCycles;
  }

 private:
  static constexpr int kReferenceCycles = 5;  // 0.1 s at rest at the pre-place pose (ours)
  static constexpr int kPersistCycles = 3;    // a change held 60 ms, not a jolt (ours)
  std::array<Eigen::Vector2d, 2> reference_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  int cycles_ = 0, held_off_ = 0;
};

ExecutionResult Execution::Run(const TaskPlan& plan, const TimedTaskPlan& timed) {
  const SampledTrajectory& s = timed.samples;
  // The controller never asks for more than this gripper can squeeze.
  GraspForceConfig grasp = config_.grasp;
  grasp.max_force_n = std::min(grasp.max_force_n, backend_.Info().gripper_max_force_n);
  grasp_prototype_ = std::make_unique<const GraspForceController>(grasp, period_);
  if (s.q.empty() || !Start(s.q.front())) return result_;
  bool carrying = false, released = false;
  TouchdownWatch touchdown;
  for (size_t k = 0; k < s.q.size(); ++k) {
    const int phase = timed.phase_of_sample[k];
    const bool carry = plan.phases[phase].carrying;
    if (carry && !carrying && !CloseOnProduct(s.q[k], phase)) break;
    // Closing in on the product the hand must reach the grasp pose: the proximity layer, which
    // sees the product's faces there by design, stands aside (CloseOnProduct: the squeeze too).
    repel_ = !plan.phases[phase].reaches_product;
    if (!carry && carrying && !released) {
      gripper_ = Gripper::kOpen;
      if (!Hold(s.q[k], phase, "release", config_.release_wait_s)) break;
    }
    carrying = carry;
    if (!Cycle(s.q[k], phase, "move")) break;
    if (carry && !released && plan.phases[phase].sets_down && touchdown.Touched(last_gripper_, config_)) {
      // The support has it: open here; the rest of the move goes on with the hand open.
      result_.touchdown_s = result_.log.back().t_s;
      gripper_ = Gripper::kOpen;
      released = true;
      if (!Hold(s.q[k], phase, "release", config_.release_wait_s)) break;
    }
  }
  if (result_.stop == ExecutionStop::kCompleted) {
    // The last set point's tracking, checked like every other.
    auto js = backend_.ReadJointState();
    if (js.ok() && static_cast<int>(js.value().position_rad.size()) == chain_.dof())
      result_.max_tracking_error_rad = result_.max_tracking_error_rad.cwiseMax(TrackingError(js.value()));
  }
  result_.duration_s = result_.log.empty() ? 0 : result_.log.back().t_s;
  return result_;
}

}  // namespace

ExecutionResult ExecuteTaskPlan(RobotBackend& backend, const SerialChain& chain, const TaskPlan& plan,
                                const TimedTaskPlan& timed, const ExecutorConfig& config, const CycleHook& hook) {
  const SampledTrajectory& s = timed.samples;
  if (timed.phase_of_sample.size() != s.q.size() || timed.phases.size() != plan.phases.size())
    ThrowInvalid("executor: the timed plan has " + std::to_string(s.q.size()) + " samples, " +
                 std::to_string(timed.phase_of_sample.size()) + " phase labels and " +
                 std::to_string(timed.phases.size()) + " phases for a plan of " + std::to_string(plan.phases.size()));
  if (static_cast<int>(backend.Info().joints.size()) != chain.dof())
    ThrowInvalid("executor: the backend's arm has " + std::to_string(backend.Info().joints.size()) +
                 " joints, the chain " + std::to_string(chain.dof()));
  for (size_t k = 0; k < s.q.size(); ++k)
    if (s.q[k].size() != chain.dof() || timed.phase_of_sample[k] < 0 ||
        timed.phase_of_sample[k] >= static_cast<int>(plan.phases.size()))
      ThrowInvalid("executor: sample " + std::to_string(k) + " has a wrong size or phase");
  Execution run(backend, chain, config, hook);
  return run.Run(plan, timed);
}

}  // namespace restock
