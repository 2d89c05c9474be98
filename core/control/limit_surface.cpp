#include "core/control/limit_surface.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace restock {
namespace {

constexpr int kTableNodes = 181;  // 13 per decade of the centre of rotation
constexpr int kTableRadial = 64, kTableAngular = 128;

double Pressure(double k, double rho) { return std::pow(std::max(0.0, 1 - std::pow(rho, k)), 1 / k); }


}  // namespace

double ContactRadius(const SoftPadModel& pad, double normal_force_n) {
  return pad.delta_m * std::pow(std::max(0.0, normal_force_n), pad.gamma);
}

double XiNu(double k) {
  // tau_max / (mu f_n a) = int p rho^2 drho / int p rho drho over the unit disc; xi nu is half.
  constexpr int n = 20000;
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i) {
    const double rho = (i + 0.5) / n, p = Pressure(k, rho);
    num += p * rho * rho;
    den += p * rho;
  }
  return 0.5 * num / den;
}

double MaxTorsionalMoment(const SoftPadModel& pad, double xi_nu, double normal_force_n) {
  const double fn = std::max(0.0, normal_force_n);
  return 2 * pad.mu * xi_nu * pad.delta_m * std::pow(fn, 1 + pad.gamma);
}

// ---- the normalised limit surface ----

LimitSurfacePoint LimitSurface::Integrate(double k, double cor, int radial, int angular) {
  // Rotation about (cor, 0) on the unit patch: each area element slides perpendicular to its
  // radius from the centre of rotation, so its friction has that direction and mu p dA magnitude.
  // Both integrands are even in y: the upper half disc, `angular` / 2 samples, is enough.
  const int half = std::max(1, angular / 2);
  double w_sum = 0, w_rho_sum = 0, force = 0, moment = 0;
  for (int i = 0; i < radial; ++i) {
    const double rho = (i + 0.5) / radial;
    const double w = Pressure(k, rho) * rho;  // p dA up to the constant d rho d theta
    w_sum += w * half;
    w_rho_sum += w * rho * half;
    for (int j = 0; j < half; ++j) {
      const double th = M_PI * (j + 0.5) / half;
      const double x = rho * std::cos(th), y = rho * std::sin(th);
      const double d = std::max(std::hypot(x - cor, y), 1e-300);
      force += w * (cor - x) / d;
      moment += w * (x * (x - cor) + y * y) / d;
    }
  }
  return {std::fabs(force / w_sum), std::fabs(moment / w_rho_sum)};
}

LimitSurface::LimitSurface(double k) : k_(k) {
  if (!(k > 0) || !std::isfinite(k)) ThrowInvalid("limit surface: pressure exponent k = " + std::to_string(k) + " must be > 0");
  xi_nu_ = XiNu(k);
  u0_ = std::log(kMinCor);
  du_ = (std::log(kMaxCor) - u0_) / (kTableNodes - 1);
  std::vector<double> lf(kTableNodes), lt(kTableNodes);
  for (int i = 0; i < kTableNodes; ++i) {
    const LimitSurfacePoint p = Integrate(k, std::exp(u0_ + i * du_), kTableRadial, kTableAngular);
    lf[i] = std::log(p.force);
    lt[i] = std::log(p.moment);
  }
  // Slopes by central differences (one-sided at the ends) make the interpolant C1.
  auto slopes = [&](const std::vector<double>& v) {
    std::vector<Hermite> h(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == v.size() ? i : i + 1;
      h[i] = {v[i], (v[b] - v[a]) / ((b - a) * du_)};
    }
    return h;
  };
  log_force_ = slopes(lf);
  log_moment_ = slopes(lt);
}

double LimitSurface::Interpolate(const std::vector<Hermite>& table, double u) const {
  const double s = std::clamp((u - u0_) / du_, 0.0, kTableNodes - 1.0);
  const int i = std::min(static_cast<int>(s), kTableNodes - 2);
  const double t = s - i, t2 = t * t, t3 = t2 * t;
  const Hermite& a = table[i];
  const Hermite& b = table[i + 1];
  return (2 * t3 - 3 * t2 + 1) * a.value + (t3 - 2 * t2 + t) * du_ * a.slope + (-2 * t3 + 3 * t2) * b.value +
         (t3 - t2) * du_ * b.slope;
}

LimitSurfacePoint LimitSurface::At(double cor) const {
  if (!(cor >= 0)) ThrowInvalid("limit surface: centre of rotation " + std::to_string(cor) + " must be >= 0");
  if (cor < kMinCor) return Integrate(k_, cor, kTableRadial, kTableAngular);
  if (cor > kMaxCor) return {1.0, std::exp(Interpolate(log_moment_, std::log(kMaxCor))) * kMaxCor / cor};
  const double u = std::log(cor);
  return {std::exp(Interpolate(log_force_, u)), std::exp(Interpolate(log_moment_, u))};
}

// ---- the least holding force ----

Expected<LimitSurfaceForce> MinimumNormalForce(const LimitSurface& ls, const SoftPadModel& pad,
                                               double tangential_force_n, double torsional_moment_nm) {
  if (!std::isfinite(tangential_force_n) || !std::isfinite(torsional_moment_nm))
    return MakeError(ErrorCode::kInvalidArgument, "limit surface: load f_t = " + std::to_string(tangential_force_n) +
                                                      " N, tau_n = " + std::to_string(torsional_moment_nm) + " N m is not finite");
  if (!(pad.mu > 0) || !(pad.delta_m > 0) || !(pad.gamma >= 0) || !std::isfinite(pad.mu + pad.delta_m + pad.gamma))
    return MakeError(ErrorCode::kInvalidArgument, "limit surface: pad constants mu = " + std::to_string(pad.mu) + ", delta = " +
                                                      std::to_string(pad.delta_m) + " m, gamma = " + std::to_string(pad.gamma) +
                                                      " must be positive");
  const double ft = std::fabs(tangential_force_n), tau = std::fabs(torsional_moment_nm);
  const double g1 = 1 + pad.gamma;
  LimitSurfaceForce out;
  const double pure_force = ft / pad.mu;
  const double pure_moment = std::pow(tau / (2 * pad.mu * ls.xi_nu() * pad.delta_m), 1 / g1);
  if (ft == 0 && tau == 0) return out;
  // h(u) = ln T - (1 + gamma) ln F falls monotonically with u = ln c; it must meet r.
  auto h = [&](double u) {
    const LimitSurfacePoint p = ls.At(std::exp(u));
    return std::log(p.moment) - g1 * std::log(p.force);
  };
  const double u_lo = std::log(LimitSurface::kMinCor), u_hi = std::log(LimitSurface::kMaxCor);
  const double r = ft > 0 && tau > 0
                       ? std::log(tau) + pad.gamma * std::log(pad.mu) - std::log(2 * ls.xi_nu() * pad.delta_m) -
                             g1 * std::log(ft)
                       : (ft > 0 ? -HUGE_VAL : HUGE_VAL);
  if (r >= h(u_lo)) {
    out.normal_force_n = pure_moment;
    out.cor = 0;
    out.regime = LimitSurfaceForce::Regime::kPureMoment;
    return out;
  }
  if (r <= h(u_hi)) {
    out.normal_force_n = pure_force;
    out.cor = HUGE_VAL;
    out.regime = LimitSurfaceForce::Regime::kPureForce;
    return out;
  }
  // Newton on u, kept inside a shrinking bracket [a, b] with h(a) > r > h(b).
  double a = u_lo, b = u_hi, u = 0.5 * (a + b);
  constexpr double kStepU = 1e-6;  // finite-difference step for h'(u)
  for (int it = 0; it < 100; ++it) {
    const double hu = h(u) - r;
    if (hu > 0) a = u; else b = u;
    if (std::fabs(hu) < 1e-12 || b - a < 1e-12) break;
    const double slope = (h(u + kStepU) - h(u - kStepU)) / (2 * kStepU);
    double next = slope < 0 ? u - hu / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    u = next;
  }
  const double cor = std::exp(u);
  out.cor = cor;
  out.normal_force_n = ft / (pad.mu * ls.At(cor).force);
  out.regime = LimitSurfaceForce::Regime::kCombined;
  return out;
}

}  // namespace restock
