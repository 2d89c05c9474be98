// Grasp-control trials in the simulated world (paper, section 4 and Figures 20-21; the grasp
// benchmark): a product lying alone on the tray is grasped by the executor along a task planned
// from its true pose (this measures the grasp controller, not perception), lifted and carried
// along the planned path to the shelf's front, then held while seeded force and torque pulses push
// it (`xfrc_applied` at its centre of mass). Every controller of a trial runs the same plan, the
// same world and the same pulses; the judge reads ground truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/control/executor.h"
#include "sim/scenario/scenario.h"

namespace restock {

/// One disturbance: a half-sine pulse of force and torque at the product's centre of mass.
struct DisturbancePulse {
  double start_s = 0, duration_s = 0;  // from the start of the hold
  Vec3 force_W = Vec3::Zero();         // peak [N], world frame
  Vec3 torque_W = Vec3::Zero();        // peak [N m]
};

struct GraspTrialOptions {
  std::string scenario;       // the trial's scene: its first tray product is replaced by `product`
  std::string product = "E";
  uint64_t seed = 1;          // placement, IK and STOMP seeds, pulses
  int pulses = 3;             // disturbance pulses during the hold (0: a plain hold)
  double pulse_force_weights = 1.0;   // peak force, in product weights (drawn in [0.5, 1] of it)
  double pulse_torque_lever_m = 0.03; // peak torque, weight times this lever (drawn in [0.5, 1] of it)
};

/// The planned part of a trial, shared by every controller.
struct GraspTrialPlan {
  GraspTrialOptions options;
  TaskPlan plan;            // pre-grasp, grasp, manipulation, hold
  TimedTaskPlan timed;
  std::vector<DisturbancePulse> pulses;
  double product_mass_kg = 0, product_mu = 0;
  int layout_draw = 0;      // the tray draw used (sim/task/scene_draw.h)
  int rejected_draws = 0;   // and how many before it the reach check rejected
};

/// Plans a trial. Errors name why none exists (no feasible grasp, no plan); placement errors throw
/// RestockError from the scenario loader as everywhere.
Expected<GraspTrialPlan> PlanGraspTrial(const GraspTrialOptions& options);

/// What the judge saw of one controller on one trial.
struct GraspTrialResult {
  ExecutionResult execution;
  bool dropped = false;  // IsDrop (sim/judge/placement_judge.h): the task judge's definition
  // Largest motion of the product in the gripper since the lift: how far the point between the pads
  // moved over the product's surface, and how far the product turned.
  double slip_mm = 0, slip_deg = 0;
  double carry_slip_mm = 0, carry_slip_deg = 0;  // the same up to the end of the carry
  double grip_mean_n = 0, grip_peak_n = 0;   // measured pad normal force while carrying and holding
  double static_min_n = 0;                   // PadHoldingForce of the held product at rest in the hold
  double static_need_mean_n = 0;             // the same for the weight in each cycle's pose, averaged
                                             // over the cycles grip_mean_n averages (the carry tilts
                                             // the product: its weight's lever changes)
  double weight_n = 0;
  std::vector<double> slip_trace_mm, slip_trace_deg;  // per logged cycle (0 before the lift)
};

/// Runs `config` on the trial in a freshly built world. Deterministic.
GraspTrialResult RunGraspTrial(const GraspTrialPlan& trial, const GraspForceConfig& config);

}  // namespace restock
