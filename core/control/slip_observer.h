// Pre-sliding observer of the grasped object (paper, section 4: "a Kalman Filter (KF) fed with the
// tactile sensor measurements ... designed according to a simplified dynamic model of the soft pad
// in contact with the manipulated object"; the model is that of ref. [2]).
//
// Both pads and the object turn together about the centre of rotation (COR) of the impending slip,
// a distance c from the patch centre (c -> large is a translation). About it, each pad's friction
// is a rotational LuGre element without bristle damping:
//   J w'   = u - sum_i (sigma0 z_i + beta w),      J = I_o + M_o c^2
//   z_i'   = w - sigma0 |w| z_i / g_i              (g_i: pad i's generalised friction limit)
//   y_i    = sigma0 z_i + beta w                   (pad i's generalised load, measured)
//   u      = y_0 + y_1 as measured                 (the load balanced in quasi-statics)
// so w' is driven by the measured load minus the model's, and w, the estimated slip velocity, is
// nonzero only while the load changes faster than the pads' pre-sliding dynamics follow.
// An extended KF: states [w, z_0, z_1], symplectic substeps inside each control period.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/common/expected.h"

namespace restock {

/// The observer's model constants and noise covariances (docs/control.md says where each is from).
struct SlipObserverConfig {
  double inertia_kgm2 = 7.4e-4;    // I_o: the object's own inertia about the grasp axis (ref. [2]'s code)
  double mass_kg = 0.35;           // M_o: nominal object mass (ref. [2]'s code; the real one is unknown)
  double sigma0_nm_per_rad = 50;   // bristle stiffness (ref. [2]'s code)
  double beta_nms_per_rad = 0.02;  // viscous term (ref. [2]'s code)
  double min_limit_nm = 1e-3;      // floor of g_i (ref. [2]'s code)
  int substeps = 20;               // model steps per control period (ours: 1 ms at 50 Hz)
  // Process noise per second on [w, z_0, z_1] and measurement noise on y_i (ours).
  double q_velocity = 1.0, q_bristle = 1e-6;  // [(rad/s)^2 / s], [rad^2 / s]
  double r_load_nm2 = 1e-6;                    // (1 mN m)^2
};

/// What the observer gets each period, per pad, from the limit surface and the readings.
struct GeneralizedLoad {
  std::array<double, 2> load_nm{};   // y_i = |tau_i| + c_i |f_t,i|, the moment about the COR
  std::array<double, 2> limit_nm{};  // g_i = the same of pad i's limit-surface point at its f_n
  double cor_m = 0;                  // c, mean of the pads' COR distances
};

/// The filter's estimate after one period.
struct SlipEstimate {
  double slip_velocity_rad_s = 0;     // w
  double saturation = 0;              // max_i sigma0 z_i / g_i: each bristle's deflection over its
                                      // sliding value (1: the pad slides), the pre-sliding measure
  std::array<double, 2> residual_nm{};  // y_i - predicted y_i, before the update
};

/// Extended Kalman filter on the model above. Deterministic; one instance per grasp.
class SlipObserver {
 public:
  SlipObserver(const SlipObserverConfig& config, double period_s);

  /// Starts at rest with the bristles holding `load` (called when the grasp closes).
  void Reset(const GeneralizedLoad& load);
  /// Predicts one period with the last input, then corrects with `load`. Errors
  /// (kInvalidArgument): a non-finite load; (kInternal): the covariance lost its finiteness.
  Expected<SlipEstimate> Step(const GeneralizedLoad& load);

  const Eigen::Vector3d& state() const { return x_; }

 private:
  Eigen::Vector3d Propagate(Eigen::Vector3d x) const;  // one period of the model
  SlipObserverConfig config_;
  double period_s_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // [w, z_0, z_1]
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity() * 1e-6;
  double input_ = 0, inertia_ = 0;
  std::array<double, 2> limit_{};
};

}  // namespace restock
