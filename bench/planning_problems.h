// The motion problems of `restock bench planning` and the judged answer of one planner to one of
// them. Five problems typical of the task (reaching into the tray among products, lifting, entering
// the shelf opening between stocked products, placing close to them, retreating) are drawn from the
// key configurations of a task that moves one tray product to the shelf, anew in every scene.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/planning/collision_world.h"
#include "core/planning/joint_planners.h"
#include "core/planning/quintic_interpolation.h"
#include "core/planning/task_planner.h"
#include "sim/cell/mujoco_backend.h"

namespace restock {

inline const char* const kPlanningScenarios[] = {"reach into tray", "lift", "enter shelf", "place near stock", "retreat"};
constexpr int kPlanningScenarioCount = 5;

/// One motion problem of a trial: its scenario (an index of kPlanningScenarios), its endpoints and
/// whether the product is held.
struct PlanningProblem {
  int scenario = 0;
  VecX start, goal;
  bool carrying = false;
};

/// The five problems of one scene, with what solving them needs: the task they come from, the
/// target's box where it stands (an obstacle for the reach) and the collision world mapped with
/// the target cut out.
struct PlanningTrialSetup {
  std::vector<PlanningProblem> problems;
  std::string target;
  TaskKeyframes task;
  CollisionShape target_box;
  std::optional<CollisionWorld> world;
};

/// The problems of the scene `backend` holds, for the first tray product (in a seeded order) that
/// has a feasible task and a place next to stock; nothing when none has, each product's reason
/// appended to `why`.
std::optional<PlanningTrialSetup> DrawPlanningProblems(MujocoBackend& backend, uint64_t seed, std::string* why);

/// One planner's answer to one problem, as the judge found it.
struct PlanningRun {
  std::string planner;
  int trial = 0, scenario = 0;
  bool solved = false;  // the planner returned a path
  bool valid = false;   // and the judge finds it valid
  double time_s = 0;    // the whole call: starting paths, planning, smoothing
  double solved_s = 0;  // when the planner had its path, before smoothing
  double length_rad = 0, jerk_mean = 0, jerk_max = 0, clearance_m = 0;
  std::string starting_path;  // the starting path the answer came from ("": an OMPL planner's own)
  int iterations = 0;         // STOMP's
  bool optimised = false;     // STOMP changed its starting path
  std::string error;
};

/// Solves `problem` with the planner `name` and judges the answer with the validity every planner
/// planned with (the same margin, limits and step), whatever the planner claims.
PlanningRun SolveAndJudge(const std::string& name, const PlanningProblem& problem, CollisionWorld& world,
                          const TaskKeyframes& task, const JointPlannerOptions& options, const MotionLimits& limits);

}  // namespace restock
