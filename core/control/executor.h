// Closed-loop execution of a timed task plan through the backend interface only (so the same code
// drives the simulator or a real arm): one 50 Hz set point per cycle, q_d(t) plus the reactive
// displacement of the proximity controller (section 3.4), kept inside the joint position and speed
// limits; the gripper driven by phase (open for the approach, closed to contact and then under
// force control, slipping control while carrying, opened at the place); every cycle logged.
//
// It stops cleanly, holding the last accepted set point and opening nothing, on a lost link, a
// command the backend rejects, a tracking error beyond the bound, a grasp that finds no contact,
// a grasp lost while carrying, or a reading that is not finite, and says which.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/control/grasp_force_controller.h"
#include "core/control/reactive_motion.h"
#include "core/planning/task_planner.h"

namespace restock {

struct ExecutorConfig {
  double max_tracking_error_rad = 0.10;  // per joint, measured minus the nearest set point the reading
                                         // can show (RobotBackend::CommandDelayS) (ours)
  double limit_margin_rad = 0.005;       // commands stay this far inside the position limits (ours)
  double speed_fraction = 0.98;          // command steps stay within this share of the speed limits (ours)
  double time_to_full_speed_s = 0.25;    // and their change per cycle within speed limit / this (ours:
                                         // twice the planner's accelerations, room for the reactive layer)
  bool reactive = true;                  // the proximity controller on (false: q_d(t) alone)
  ReactiveMotionConfig reactive_motion;
  GraspForceConfig grasp;
  double close_speed_m_s = 0.05;         // closing to contact, opening rate (ours)
  double contact_force_n = 0.3;          // a pad pressing more has touched (ours)
  double grasp_settle_s = 0.3;           // force control before the lift starts (ours)
  double release_wait_s = 0.4;           // opening at the place before the retreat (ours)
  double grasp_lost_closing_m = 0.005;   // fingers closing this far past the contact opening: lost (ours)
  // Guarded placing (ours): in the phase that sets the product down (TaskPhase::sets_down), the
  // load the pads carry along its direction at the phase's start (the weight, averaged over 0.1 s)
  // falling by more than this share of it (and at least touchdown_min_n) for 60 ms means the
  // support has the product: the gripper opens there instead of pressing it on down.
  double touchdown_fraction = 0.2;
  double touchdown_min_n = 0.5;
};

/// Why an execution ended.
enum class ExecutionStop {
  kCompleted,
  kLinkLost,         // the backend stopped answering
  kCommandRejected,  // the backend refused a set point or a gripper command
  kTrackingError,    // a joint lagged its set point beyond the bound
  kNoContact,        // the gripper closed fully without touching the product
  kGraspLost,        // while carrying, the fingers closed past the product's width
  kBadReading,       // a reading was not finite
};
const char* ToString(ExecutionStop stop);

/// What the executor did and read in one cycle.
struct ExecutionSample {
  double t_s = 0;                      // backend clock after the cycle
  int phase = 0;                       // index into the plan's phases
  std::string action;                  // "move", "close", "settle", "release"
  VecX q_planned, q_command, q_measured;
  VecX delta_q;                        // the reactive displacement added (zero without it)
  std::array<double, 4> proximity_m{}; // the four distances (the out-of-range value beyond range)
  std::array<bool, 4> trigger{};       // eq. 3's state per sensor
  double opening_m = 0;
  double grip_command_n = 0, static_n = 0, dynamic_n = 0;  // 0 when not under force control
  std::array<double, 2> normal_n{}, tangential_n{}, torsion_nm{};
  double slip_velocity_rad_s = 0;
};

struct ExecutionResult {
  ExecutionStop stop = ExecutionStop::kCompleted;
  std::string message;            // names the joint, value or reading when it stopped early
  int last_phase = 0;             // the phase it was in when it ended
  VecX max_tracking_error_rad;    // per joint, over the whole run
  double duration_s = 0;          // backend time from start to end
  double touchdown_s = -1;        // when the placing move met the support and opened early (-1: it did not)
  std::vector<ExecutionSample> log;
};

/// Called after every cycle with the sample just logged (pictures, fault injection, tests).
using CycleHook = std::function<void(const ExecutionSample&)>;

/// Streams `timed` (from TimeTaskPlan of `plan`) through `backend`; the gripper closes when the
/// plan starts carrying and opens when it stops. `chain` must describe the backend's arm and hold
/// frames prox1..prox4 when `config.reactive`. Never throws on backend trouble: it returns the
/// reason. Preconditions (checked, RestockError): the plan, its timing and the chain agree in size.
ExecutionResult ExecuteTaskPlan(RobotBackend& backend, const SerialChain& chain, const TaskPlan& plan,
                                const TimedTaskPlan& timed, const ExecutorConfig& config,
                                const CycleHook& hook = {});

}  // namespace restock
