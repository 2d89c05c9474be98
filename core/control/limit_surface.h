// The limit surface (LS) of a soft fingertip pad (paper, section 4; its refs. [2] Costanzo, De Maria
// and Natale, ICRA 2018, and [27] Cirillo et al., ICRA 2017): the set of tangential force f_t and
// torsional moment tau_n a pad pressed with f_n transmits before it slides, and from it the least
// f_n that holds a measured (f_t, tau_n). docs/control.md derives every formula.
//
//   pressure      p(rho) ~ (1 - (rho / a)^k)^(1/k)      over a disc of radius a = delta f_n^gamma
//   limits        f_t,max = mu f_n,   tau_max = 2 mu xi_k nu_k delta f_n^(1 + gamma)
//   LS            (f_t / f_t,max, tau_n / tau_max) = (F(c), T(c)) as the normalised centre of
//                 rotation c (its distance from the patch centre over a) runs from 0 to infinity.
#pragma once

#include <vector>

#include "core/common/expected.h"

namespace restock {

/// Contact constants of one soft pad against one product.
struct SoftPadModel {
  double mu = 0.6;            // sliding friction coefficient (the product's, from the catalog)
  double delta_m = 0.004353;  // contact radius a = delta f_n^gamma [m, N] (ref. [2]'s code)
  double gamma = 0.2569;      // (ref. [2]'s code)
  double k = 4;               // pressure distribution exponent (ref. [27])
};

/// Radius of the contact patch at normal force f_n: a = delta f_n^gamma.
double ContactRadius(const SoftPadModel& pad, double normal_force_n);

/// xi_k nu_k: tau_max / (2 mu a f_n) for the pressure exponent k (0.3177 for k = 4, 1/3 for a
/// uniform disc), by quadrature.
double XiNu(double k);

/// The largest torsional moment the pad holds without a tangential load:
/// tau_max = 2 mu xi_k nu_k delta f_n^(1 + gamma).
double MaxTorsionalMoment(const SoftPadModel& pad, double xi_nu, double normal_force_n);

/// A point of the normalised limit surface.
struct LimitSurfacePoint {
  double force = 0;   // f_t / (mu f_n), in [0, 1]
  double moment = 0;  // tau_n / tau_max, in [0, 1]
};

/// The normalised LS of one pressure exponent k, tabulated once over the centre of rotation
/// (log-spaced from 1e-3 to 1e3 patch radii) and interpolated by cubic Hermite segments. Immutable
/// after construction; safe to share between threads.
class LimitSurface {
 public:
  /// Tabulates the LS of exponent `k` (> 0): about 25 ms.
  explicit LimitSurface(double k = 4);

  double k() const { return k_; }
  double xi_nu() const { return xi_nu_; }

  /// The LS point at normalised centre of rotation `cor` (>= 0), from the table.
  LimitSurfacePoint At(double cor) const;

  /// The same point by direct quadrature over the patch (slow; for tables and tests).
  static LimitSurfacePoint Integrate(double k, double cor, int radial = 160, int angular = 320);

  /// Smallest and largest tabulated centre of rotation.
  static constexpr double kMinCor = 1e-3, kMaxCor = 1e3;

 private:
  struct Hermite {
    double value, slope;
  };
  double Interpolate(const std::vector<Hermite>& table, double u) const;
  double k_ = 4, xi_nu_ = 0;
  double u0_ = 0, du_ = 0;                  // table abscissa u = ln(cor)
  std::vector<Hermite> log_force_, log_moment_;  // ln F(u), ln T(u) and their slopes in u
};

/// The least normal force at which a pad holds a measured load, and where on the LS it lies.
struct LimitSurfaceForce {
  double normal_force_n = 0;
  double cor = 0;              // normalised centre of rotation of the impending slip
  enum class Regime { kNoLoad, kPureForce, kPureMoment, kCombined } regime = Regime::kNoLoad;
};

/// Solves for the f_n that puts (f_t, tau_n) on the LS. Eliminating f_n leaves an equation in the
/// centre of rotation alone, T(c) / F(c)^(1 + gamma) = tau_n mu^gamma / (2 xi nu delta f_t^(1 + gamma)),
/// solved by Newton's method on ln c (safeguarded by bisection); then f_n = f_t / (mu F(c)).
/// Beyond the table's ends the closed forms hold: f_t / mu (pure force) and
/// (tau_n / (2 mu xi nu delta))^(1 / (1 + gamma)) (pure moment). Errors (kInvalidArgument): a
/// NaN or infinite load, or pad constants out of their domain, named in the message.
Expected<LimitSurfaceForce> MinimumNormalForce(const LimitSurface& ls, const SoftPadModel& pad,
                                               double tangential_force_n, double torsional_moment_nm);

}  // namespace restock
