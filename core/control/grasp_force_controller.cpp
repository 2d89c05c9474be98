#include "core/control/grasp_force_controller.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace restock {
namespace {


bool Finite(const PadReading& p) {
  return std::isfinite(p.normal_force_n) && p.tangential_force_n.allFinite() && std::isfinite(p.torsional_moment_nm);
}

}  // namespace

Expected<GraspForceLaw> ParseGraspForceLaw(const std::string& name) {
  if (name == "slipping") return GraspForceLaw::kSlipping;
  if (name == "static") return GraspForceLaw::kStatic;
  if (name == "constant") return GraspForceLaw::kConstant;
  return MakeError(ErrorCode::kInvalidArgument,
                   "grasp control '" + name + "' is not one of: slipping, static, constant");
}

const char* ToString(GraspForceLaw law) {
  switch (law) {
    case GraspForceLaw::kSlipping: return "slipping";
    case GraspForceLaw::kStatic: return "static";
    case GraspForceLaw::kConstant: return "constant";
  }
  return "?";
}

GraspForceController::GraspForceController(const GraspForceConfig& config, double period_s)
    : config_(config), period_s_(period_s), ls_(config.pad.k), observer_(config.observer, period_s) {
  const auto& c = config;
  if (!(period_s > 0)) ThrowInvalid("grasp control: period " + std::to_string(period_s) + " s must be positive");
  if (!(c.max_force_n > 0) || !(c.min_force_n >= 0) || c.min_force_n > c.max_force_n)
    ThrowInvalid("grasp control: force range [" + std::to_string(c.min_force_n) + ", " + std::to_string(c.max_force_n) + "] N is empty");
  if (!(c.safety_factor >= 1)) ThrowInvalid("grasp control: safety factor " + std::to_string(c.safety_factor) + " must be >= 1");
  if (c.law == GraspForceLaw::kConstant && !(c.constant_force_n > 0 && c.constant_force_n <= c.max_force_n))
    ThrowInvalid("grasp control: constant force " + std::to_string(c.constant_force_n) + " N must lie in (0, " +
                 std::to_string(c.max_force_n) + "]");
  if (!(c.dynamic.ki > 0) || !(c.dynamic.kdc > 0) || !(c.dynamic.kp >= 0))
    ThrowInvalid("grasp control: dynamic gains K_i " + std::to_string(c.dynamic.ki) + ", K_dc " + std::to_string(c.dynamic.kdc) +
                 ", K_p " + std::to_string(c.dynamic.kp) + " must be positive");
}

Expected<GraspForceOutput> GraspForceController::Measure(const GripperReading& reading) const {
  GraspForceOutput out;
  const SoftPadModel& pad = config_.pad;
  double cor_sum = 0;
  for (int i = 0; i < 2; ++i) {
    const PadReading& p = reading.pads[i];
    if (!Finite(p))
      return MakeError(ErrorCode::kInvalidArgument, "grasp control: pad " + std::to_string(i) + " reading (f_n " +
                                                        std::to_string(p.normal_force_n) + ", tau " + std::to_string(p.torsional_moment_nm) +
                                                        ") is not finite");
    const double ft = p.tangential_force_n.norm(), tau = std::fabs(p.torsional_moment_nm);
    auto ls = MinimumNormalForce(ls_, pad, ft, tau);
    if (!ls.ok()) return ls.error();
    out.pads[i] = ls.value();
    // The generalised load about the COR, and the same of the LS point at the force applied now.
    const double fn = std::max(p.normal_force_n, config_.min_contact_force_n);
    const double a = ContactRadius(pad, fn);
    const double cor_ratio = std::min(ls.value().cor, config_.max_cor_ratio);
    const double c = cor_ratio * a;
    const LimitSurfacePoint lsp = ls_.At(cor_ratio);
    out.load.load_nm[i] = tau + c * ft;
    out.load.limit_nm[i] = MaxTorsionalMoment(pad, ls_.xi_nu(), fn) * lsp.moment + c * pad.mu * fn * lsp.force;
    cor_sum += c;
  }
  out.load.cor_m = cor_sum / 2;
  const double ls_force = std::max(out.pads[0].normal_force_n, out.pads[1].normal_force_n);
  out.static_n = std::clamp(config_.safety_factor * ls_force, config_.min_force_n, config_.max_force_n);
  return out;
}

Status GraspForceController::Start(const GripperReading& reading) {
  auto m = Measure(reading);
  if (!m.ok()) return m.error();
  observer_.Reset(m.value().load);
  integrator_n_ = 0;
  static_n_ = m.value().static_n;
  return Status::Ok();
}

Expected<GraspForceOutput> GraspForceController::Step(const GripperReading& reading) {
  auto measured = Measure(reading);
  if (!measured.ok()) return measured.error();
  GraspForceOutput out = std::move(measured).value();
  // The static part rises with the load at once but falls only at the release rate: a load that
  // dips for a moment (the arm decelerating) comes back before the grip has gone.
  if (config_.release_time_constant_s > 0)
    out.static_n = std::max(out.static_n, static_n_ * std::exp(-period_s_ / config_.release_time_constant_s));
  static_n_ = out.static_n;
  auto slip = observer_.Step(out.load);
  if (!slip.ok()) return slip.error();
  out.slip = slip.value();

  // G(s) = K_i / (s + K_i / K_dc), discretised exactly for an input held over the period.
  const DynamicForceGains& g = config_.dynamic;
  const double e = std::max(0.0, std::fabs(out.slip.slip_velocity_rad_s) - g.dead_zone_rad_s) +
                   g.saturation_weight * std::max(0.0, out.slip.saturation - 1 / config_.safety_factor);
  const double decay = std::exp(-g.ki / g.kdc * period_s_);
  integrator_n_ = decay * integrator_n_ + g.kdc * (1 - decay) * e;
  const double headroom = std::max(0.0, config_.max_force_n - out.static_n);
  integrator_n_ = std::min(integrator_n_, headroom);  // anti-windup: never integrate past saturation
  out.dynamic_n = std::min(integrator_n_ + g.kp * e, headroom);

  switch (config_.law) {
    case GraspForceLaw::kSlipping: out.command_n = out.static_n + out.dynamic_n; break;
    case GraspForceLaw::kStatic: out.command_n = out.static_n; break;
    case GraspForceLaw::kConstant: out.command_n = config_.constant_force_n; break;
  }
  out.command_n = std::clamp(out.command_n, 0.0, config_.max_force_n);
  return out;
}

Expected<GraspForceConfig> NamedGraspController(const std::string& name, double mass_kg, double mu,
                                                double max_force_n) {
  GraspForceConfig c;
  c.pad.mu = mu;
  c.max_force_n = max_force_n;
  if (name == "slipping") {
    c.law = GraspForceLaw::kSlipping;
  } else if (name == "static") {
    c.law = GraspForceLaw::kStatic;
  } else if (name == "constant_min") {
    c.law = GraspForceLaw::kConstant;
    c.constant_force_n = mass_kg * kGravity / (2 * mu);
  } else if (name == "constant_max") {
    c.law = GraspForceLaw::kConstant;
    c.constant_force_n = max_force_n;
  } else {
    return MakeError(ErrorCode::kInvalidArgument, "grasp controller '" + name +
                                                      "' is not one of: slipping, static, constant_min, constant_max");
  }
  return c;
}

}  // namespace restock
