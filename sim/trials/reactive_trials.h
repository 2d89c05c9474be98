// Reactive-motion trials in the simulated world (paper, section 5, Figures 22 and 23; the reactive
// benchmark): a product is taken from the tray and placed on shelf board 1 close beside stock the
// workspace map does not contain (`unmapped`), entering the shelf on a slant towards that stock, so
// the planned path brushes it. The executor runs the same plan with and without the proximity
// layer; the judge reads ground truth: contacts of the gripper or the held product with the stock
// or the shelf, the smallest true distance to them, and where the product ends up.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/control/executor.h"
#include "sim/judge/placement_judge.h"

namespace restock {

struct ReactiveTrialOptions {
  std::string scenario;          // the tray product to move and the unmapped stock (first of each)
  uint64_t seed = 1;             // the offsets below, IK and STOMP
  double gap_min_m = 0.003, gap_max_m = 0.015;   // product side to stock side at the target (ours)
  double slant_min_deg = 8, slant_max_deg = 16;  // the entry's turn towards the stock (ours)
  double place_depth_m = 0.22;   // target depth behind the shelf front (ours)
};

/// The planned part of a trial, shared by both runs.
struct ReactiveTrialPlan {
  ReactiveTrialOptions options;
  TaskPlan plan;
  TimedTaskPlan timed;
  Vec3 place_point_B = Vec3::Zero();
  double stock_y_m = 0;       // where the unmapped stock stands on the board
  double gap_m = 0, slant_deg = 0;
  int side = 1;  // +1: the stock is on the target's +y side
};

/// Plans a trial. Errors name why none exists (no grasp, no plan).
Expected<ReactiveTrialPlan> PlanReactiveTrial(const ReactiveTrialOptions& options);

struct ReactiveTrialResult {
  ExecutionResult execution;
  bool collided = false;            // a contact of the gripper or held product with stock or shelf
  double peak_contact_n = 0;        // the largest such contact's normal force
  std::string first_contact;        // "gripper_geom / stock" at the first one
  std::optional<double> min_distance_m;  // smallest true distance of gripper and product to them,
                                         // from the release on; none when the run stopped before it
  std::optional<double> first_contact_s;  // when the first such contact passed the threshold
  std::optional<double> stock_seen_s;     // when a sensor's ray first met the stock within its d_m
  double period_s = 0;              // the backend's control period
  double placement_error_m = 0;     // horizontal distance of the product's base from its target
  std::vector<double> t_s;          // per cycle: time, true minimum distance
  std::vector<double> distance_m;
};

/// Runs the trial with the reactive layer on or off in a freshly built world. Deterministic.
ReactiveTrialResult RunReactiveTrial(const ReactiveTrialPlan& trial, bool reactive);

/// Whether the run without the layer had the stock within a sensor's trigger distance (d_m) more
/// than one control period before anything touched it (a set point sent on a reading acts one
/// period later). A trial where it did not (the stock met face-on, or by a finger before the palm's
/// sideways rays pass its front) cannot test the layer: it is a blind draw, and the benchmark draws
/// another, as the task's scene generator redraws a target the arm cannot reach.
bool StockSeenBeforeTouched(const ReactiveTrialResult& without_layer);

/// The judge's contact threshold [N]: a touch above it is a collision, as in the task's judge.
constexpr double kReactiveContactThresholdN = kPressThresholdN;

}  // namespace restock
