// The whole shelf-refill task in the simulated world (paper, section 5; docs/task.md): for each target
// in turn, through the backend, perceive it on the tray, map the workspace, plan the five phases,
// execute them under the reactive controllers, and judge the placement from ground truth. The
// robot side (perception, planning, control) is core/'s; this file adds the world, the judge and
// the bookkeeping, so it lives in sim/.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/backend/remote_backend.h"
#include "core/control/executor.h"
#include "core/planning/joint_planners.h"
#include "sim/judge/contact_monitor.h"
#include "sim/task/fault_injection.h"
#include "sim/task/planning_scene.h"
#include "sim/sensors/gl_context.h"
#include "sim/judge/placement_judge.h"
#include "sim/judge/scoring.h"
#include "sim/world/world.h"

namespace restock {

struct TaskRunOptions {
  std::string scenario;
  std::optional<uint64_t> seed;          // overrides the scenario's
  std::vector<std::string> targets;      // tray labels in order; empty: every tray product the
                                         // gripper spans, in the scenario's order
  std::string planner = "STOMP";         // or an OMPL planner's name
  bool reactive = true;                  // the proximity layer
  std::string grasp_control = "slipping";  // slipping | static | constant (the gripper's maximum)
  std::string method = "fast";           // OPRANSAC implementation
  int board = 1;                         // the shelf board the targets go on
  double settle_s = 1.0;                 // after the retreat, before the judge looks (ours)
  double turn_budget_s = 60;             // simulated time one target's motion may take (ours)
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;  // per planner call: collision queries
                                         // by default; a wall time makes the result depend on the machine
  std::string backend = "sim";           // or remote://HOST:PORT: the same task over the links of
                                         // `restock serve` (core/backend/remote_backend.h)
  int retries = 1;                       // rounds that try again, after the others, each target whose
                                         // turn ended before anything moved (ours; docs/task.md)
  double carry_tilt_deg = kCarriedTiltDeg;  // the planned carry keeps the product within this of
                                            // upright (sim/task/planning_scene.h; 180: no bound)
};

/// Wall and simulated time of one stage of a target's turn.
struct StageTime {
  std::string stage;  // perceive, map, plan, execute, settle
  double wall_s = 0, sim_s = 0;
};

/// The planner's work over one target's turn: what a budget counted in queries makes repeatable.
struct PlanningWork {
  int calls = 0, failed = 0;  // planner calls, and those that returned no path
  int64_t queries = 0;        // collision queries the calls that found a path spent
  int iterations = 0;         // STOMP's iterations in those calls
};

/// When another product than the target first moved past the judge's others_moved_m during the
/// turn's motion: which, in which phase, how far into it, at what simulated time.
struct OtherMoved {
  std::string instance, phase;
  std::string last_touched_by;  // the robot's or held product's geom that last touched it ("": none)
  double into_phase_s = 0;
  double sim_t_s = -1;
};

/// How an earlier turn of the same target ended (not recognised, no grasp, no plan).
struct EarlierAttempt {
  FailureCause cause = FailureCause::kNone;
  std::string message;
};

/// One target's turn, as result.json records it; after a retry, its last turn, with the earlier
/// turns' times and planning work added in.
struct TargetRecord {
  std::string label, instance;
  FailureCause cause = FailureCause::kNone;  // kNone: success
  std::string message;                       // what stopped it, from the stage that failed
  double fitness = 0;                        // the recognizer's eq. 2
  bool within_reach = true;                  // ground truth: some grasp of it has IK at all (report only)
  std::optional<PoseError> perceived_error;  // the perceived pose against the truth (right cluster)
  PlacementVerdict verdict;                  // when the executor completed
  Vec3 place_point_B = Vec3::Zero();
  std::string grasp_rule;                    // the planned grasp's rule (core/planning/grasp_planner.h)
  double slip_mm = 0, slip_deg = 0;          // in the grasp, from the lift to the release
  Press peak_press;                          // the hardest press of the turn
  std::vector<StageTime> times;
  PlanningWork planning;
  std::string stale_judge;                   // over a link: why the judge's twin missed a sync (the
                                             // judge saw old state; such a turn is never a success)
  ExecutionResult execution;                 // every cycle, for the plots
  std::vector<EarlierAttempt> earlier_attempts;  // turns of this target that ended before anything moved
  OtherMoved first_other_moved;              // the first other product the motion moved past the
                                             // judge's bound, and when (empty instance: none)
  bool success() const { return cause == FailureCause::kNone; }
};

struct TaskRunResult {
  std::string scenario_file;
  uint64_t seed = 0;
  std::string robot_description;         // the robot's description file
  std::vector<std::string> joint_names;  // its arm joints, base to tip
  RandomizationDraw randomization;       // what the seed drew (applied: false when nothing is randomised)
  int layout_draw = 0;                   // the tray draw run (sim/task/scene_draw.h)
  std::vector<std::string> rejected_draws;  // and why each before it was rejected
  std::vector<FiredFault> faults_fired;  // the scenario's faults as they fired
  std::vector<std::string> faults_unfired;  // and those whose turn or phase never came
  double calibration_error_mm = 0, calibration_error_deg = 0;
  std::vector<TargetRecord> targets;
  std::string stopped_early;  // why the remaining targets were not tried (empty: all were)
  std::string backend = "sim";
  std::vector<std::string> link_events;  // over a remote link: what the link did, in order
  int skipped_ticks = 0;                 // over a remote link: cycles the client was late for
};

class Renderer;

/// What a caller can watch: every executed cycle (pictures, fault injection, tests), and the scene
/// before the first target and after the last ("before", "after"). The world is the served one,
/// or over a remote link its twin at the same tick; the renderer draws it (null without GL).
struct TaskWatch {
  std::function<void(const World&, const TargetRecord&, const ExecutionSample&)> cycle;
  std::function<void(World&, Renderer*, const std::string& moment)> scene;
};

/// A success judged on a twin that missed a sync is no success: link_lost, saying so. Other
/// outcomes stand (the failure came first); `stale_judge` stays in the record either way.
void RefuseStaleVerdict(TargetRecord& rec);

/// Runs the task. Throws RestockError for bad options (an unknown target, planner or controller,
/// a bad scenario, a backend that cannot be reached or serves another scenario); a target that
/// fails is recorded with its cause and the run goes on with the next one where that is safe:
/// after a clean stop with nothing in the hand. Otherwise (the link lost, the arm blocked or a
/// product still gripped) the rest are not tried: each is recorded with cause not_tried, and
/// `stopped_early` says why. A target whose turn ended before anything moved is tried again
/// after the others, `options.retries` times at most; its record is its last turn's.
TaskRunResult RunShelfRefill(const TaskRunOptions& options, GlContext& gl, const TaskWatch& watch = {});

}  // namespace restock
