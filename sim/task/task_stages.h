// The stages of one target's turn (paper, section 5), in the order RunTurn (sim/task/task_run.cpp)
// calls them: perceive, map, choose the place, plan, execute, settle, judge. Each takes the
// turn's fixed parts and what the stages before it made, and returns what it makes; the target's
// record gathers the messages, times and planner work, and the judge's facts what each found.
#pragma once

#include <functional>
#include <map>
#include <vector>

#include "core/backend/robot_backend.h"
#include "core/perception/opransac.h"
#include "core/perception/recognizer.h"
#include "core/planning/task_planner.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/fault_injection.h"
#include "sim/task/planning_scene.h"
#include "sim/task/task_run.h"

namespace restock {

/// What every stage of a turn shares: the run's options, the body, the world the judge reads and
/// what the run prepared once (calibration, models, aligner), with the row placed so far.
struct TurnContext {
  const TaskRunOptions& options;
  RobotBackend& robot;                  // the body: the simulator in-process, or a remote link
  World& w;                             // what the judge reads: the served world, or its synced twin
  MujocoBackend* sim;                   // in-process only: faults and the disconnected settle
  const std::function<Status()>& sync;  // brings `w` to the robot's tick (nothing to do in-process);
                                        // an error: `w` is left at the last tick it saw
  const Pose& X_BC;
  const ModelLibrary& library;
  const Opransac& aligner;
  const std::map<std::string, Expected<Vec3>>& places;  // each target's place by instance (RowPlaces)
  const TaskWatch& watch;
  FaultInjector& faults;
};

/// How a stage ended: the turn goes on, the turn is over (the run goes on to the next target),
/// or the run is over (the link was lost: nothing more can be asked of the body).
enum class StageEnd { kNext, kTurnOver, kRunOver };

/// A stage's output that ends the turn or the run where it stands.
template <typename Output>
Output EndedAt(StageEnd end) {
  Output out;
  out.end = end;
  return out;
}

/// Syncs the judge's world; a sync that fails leaves it on old state, which the record keeps
/// (the first reason only), so that the turn cannot be a success.
void SyncJudge(const TurnContext& t, TargetRecord& rec);

/// The target as the turn starts: its catalog entry and the ground truth perception is scored
/// against. Also records whether some grasp of it is within the arm's reach at all.
struct TurnStart {
  const ProductSpec* spec = nullptr;
  std::vector<ProductTruth> truths;
  std::vector<const ProductSpec*> specs;  // of each truth
};
TurnStart StartTurn(const TurnContext& t, TargetRecord& rec);

/// Perceive: the tray camera's capture (after its `perceive` faults), segmented, the target
/// recognised and localised; scored against the truth for the judge. kTurnOver when the target
/// was not recognised, kRunOver when no frame came.
struct Perceived {
  StageEnd end = StageEnd::kNext;
  Pose X_BO = Pose::Identity();  // the perceived pose
  SensorScan tray_products;      // every cluster the tray camera segmented, for the map
};
Perceived Perceive(const TurnContext& t, const TurnStart& start, TargetRecord& rec, TargetFacts& facts);

/// Map: the collision world from the robot's workspace camera and the tray camera's products,
/// the perceived target left out.
CollisionWorld MapWorkspace(const TurnContext& t, const ProductSpec& spec, const Perceived& seen, TargetRecord& rec);

/// Choose the place: the target's own place in the row on the target board (RowPlaces), kept for
/// it while it waits. kTurnOver (no plan) when the row had no room for it.
struct Place {
  StageEnd end = StageEnd::kNext;
  Vec3 point_B = Vec3::Zero();
  double radius_m = 0;  // the footprint the place keeps free
};
Place ChoosePlace(const TurnContext& t, const ProductSpec& spec, TargetRecord& rec, TargetFacts& facts);

/// Plan: the five phases from the arm's state to the place, timed, every planner call counted
/// in the record; the faults learn each phase's duration. kTurnOver on no grasp or no plan,
/// kRunOver when the joint state could not be read.
struct Planned {
  StageEnd end = StageEnd::kNext;
  TaskPlan plan;
  TimedTaskPlan timed;
};
Planned PlanTurn(const TurnContext& t, CollisionWorld& collision, const ProductSpec& spec, const Pose& X_BO,
                 const Place& place, TargetRecord& rec, TargetFacts& facts);

/// Execute: the timed plan under the reactive and grasp controllers, watching every cycle for
/// presses, the product's slip in the grasp and the first other product moved from `before` (the
/// judge's snapshot, TrueProductPoses), and firing the faults due.
void Execute(const TurnContext& t, const CollisionWorld& collision, const ProductSpec& spec, const Planned& planned,
             int body, const std::vector<ProductTruth>& before, TargetRecord& rec, TargetFacts& facts);

/// Settle: the body waits for the products to come to rest (or, with the link lost, the
/// simulator runs on alone while the robot's controller holds the arm).
void Settle(const TurnContext& t, TargetRecord& rec);

/// Judge: where the product stands and what else moved since `before` (the truth before the
/// motion), from the judge's world; the place joins the row when the motion completed.
void Judge(const TurnContext& t, int body, const Place& place, const std::vector<ProductTruth>& before,
           TargetRecord& rec, TargetFacts& facts);

}  // namespace restock
