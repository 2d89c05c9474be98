// Proximity-based reactive motion control (paper, section 3.4, eqs. 3-5). Per sensor i, a trigger
// with hysteresis between d_m and d_M (eq. 3) switches on a virtual force along -z of the
// sensor frame, f_i = [0 0 -alpha / d_i] (eq. 4); the forces become a joint displacement
// delta_q = beta sum_i J_i(q)^T R_si f_i (eq. 5), with J_i the linear rows of the arm Jacobian to
// sensor frame i, low-pass filtered before it is added to the planned q_d(t).
//
// Units (docs/control.md): d in m, alpha in N m (the paper's 5 N mm = 0.005 N m) so f_i is in N;
// J_i^T f_i is a joint torque in N m; beta in rad / (N m) turns it into radians.
#pragma once

#include <array>

#include "core/backend/robot_backend.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// The two thresholds of one sensor's trigger (eq. 3).
struct ProximityTrigger {
  double on_m = 0.05;   // d_m: switches on below it
  double off_m = 0.10;  // d_M: switches off above it
};

struct ReactiveMotionConfig {
  // Paper, section 5: d_m = 50 mm, d_M = 100 mm for sensors 1, 2, 4; 70 / 170 mm for sensor 3.
  std::array<ProximityTrigger, 4> triggers{{{0.05, 0.10}, {0.05, 0.10}, {0.07, 0.17}, {0.05, 0.10}}};
  double alpha_nm = 0.005;          // paper: 5 N mm
  double beta_rad_per_nm = 0.3;     // paper: 0.3 rad / (N m)
  double cutoff_hz = 2.0;           // first-order low-pass on delta_q while the push grows (ours)
  double release_cutoff_hz = 0.5;   // and while it shrinks: the arm rejoins its plan slowly (ours)
  // The push moves no point of the hand faster than this: ISO 10218-1's reduced speed for motion
  // nobody planned. Unbounded, a first sighting at 5 mm threw the hand 80 mm sideways in 0.1 s and
  // turned the held product in the grasp. Points up to `hand_reach_m` from the sensors count.
  double max_push_speed_m_s = 0.25;
  double hand_reach_m = 0.20;       // the palm's sensors to the far end of a held product (ours)
  double min_distance_m = 0.005;    // d_i is floored here so f_i stays bounded (ours)
  // A sensor whose in-range reading stays bit-identical this many periods while it moves this far
  // is stuck: a live sensor's reading always carries some noise (ours: 0.5 s, 3 cm).
  int stuck_periods = 25;
  double stuck_motion_m = 0.03;
};

/// One period's output.
struct ReactiveMotionOutput {
  VecX delta_q;                     // filtered joint displacement to add to q_d
  VecX raw_delta_q;                 // eq. 5 before the filter
  std::array<bool, 4> active{};     // trigger states s_k
  std::array<Vec3, 4> force_B{};    // R_si f_i: each virtual force in the base frame [N]
};

/// The controller; stepped once per control period with the measured joints and the readings.
class ReactiveMotionController {
 public:
  /// `sensor_frames`: the chain frames of prox1..prox4 (the sensor looks along +z of its frame).
  /// Borrows `chain`, which must outlive the controller. Preconditions (checked, RestockError): valid frames, d_m < d_M, positive gains and period.
  ReactiveMotionController(const SerialChain& chain, const std::array<int, 4>& sensor_frames,
                           const ReactiveMotionConfig& config, double period_s);

  /// Clears the triggers and the filter (delta_q back to zero).
  void Reset();
  /// One period. With `repel` false (the hand closing in on the product it is to grasp, whose
  /// faces the sensors see by design) the readings are still checked and the triggers still
  /// switch, but no force acts, so delta_q decays through the filter to zero. Errors
  /// (kInvalidArgument): q of the wrong size or not finite, a sensor that reads nothing (NaN), a
  /// sensor stuck (see ReactiveMotionConfig::stuck_periods); each names the sensor.
  Expected<ReactiveMotionOutput> Step(const VecX& q, const ProximityReading& reading, bool repel = true);

 private:
  Status CheckNotStuck(int sensor, const VecX& q, const ProximityReading& reading);
  double SpeedScale(const VecX& q, const VecX& step) const;  // <= 1: keeps the push's speed limit
  const SerialChain& chain_;
  std::array<int, 4> frames_;
  ReactiveMotionConfig config_;
  double smoothing_, release_smoothing_;  // first-order filter weights per period
  std::array<bool, 4> active_{};
  VecX filtered_;
  double period_s_;
  // Stuck detection: the repeated reading, since when, and where the sensor was then.
  std::array<double, 4> held_m_{};
  std::array<int, 4> held_periods_{};
  std::array<Vec3, 4> held_from_B_{};
};

}  // namespace restock
