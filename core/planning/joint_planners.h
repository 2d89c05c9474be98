// Joint-space planners by name behind one signature, so the task planner, `restock plan` and the
// planning benchmark swap STOMP and the eleven OMPL planners freely (OMPL's Planner idea).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "core/planning/ompl_planners.h"
#include "core/planning/path_validity.h"
#include "core/planning/stomp.h"

namespace restock {

/// A planner's answer and how it came about (the planning benchmark records it).
struct JointPlan {
  std::vector<VecX> waypoints;  // start, ..., goal
  std::string starting_path;    // the starting path it came from ("joint line", "TCP line",
                                // "raised 0.15 m", ...), or "" for an OMPL planner's own path
  int iterations = 0;           // STOMP's iterations, over every starting path it tried
  int64_t queries = 0;          // collision queries the whole call spent (its budget's count)
  bool optimised = false;       // STOMP changed its starting path (false: returned it as it was)
  double solved_s = 0;          // when a valid path was in hand, before smoothing
};

/// A joint-space planner from start to goal, or why not.
using JointPlanner = std::function<Expected<JointPlan>(const VecX& start, const VecX& goal)>;

/// The default planning budget in collision queries (docs/planning.md, "Planners by name").
inline constexpr int64_t kDefaultPlanningQueries = 150000;

/// Every planner name: "STOMP", then OmplPlannerNames() ("BKPIECE", ..., "TRRT").
std::vector<std::string> JointPlannerNames();

/// Whether `name` is a planner; the error (kNotFound) lists the known ones.
Status CheckPlannerName(const std::string& name);

/// What every planner gets alike: one validity definition, one budget, the same starting paths
/// and the same smoothing.
struct JointPlannerOptions {
  PathValidity validity;
  // Per call, for everything the planner does: collision queries by default, so that a seed gives
  // one outcome on any machine (ours: about MoveIt's 5 s default planning time on the 2-core
  // machine of docs/planning.md); a wall time only when a user asks for one.
  BudgetSpec budget{kDefaultPlanningQueries, 0};
  // Starting paths, tried in this order: the straight joint line, the TCP's straight line
  // (StraightTcpPath), then paths lifted by each of these heights first (RaisedPath). STOMP
  // optimises from each in turn, the iterations shared equally; an OMPL planner takes the first
  // that is valid as it is, and plans otherwise. Off: only the straight joint line, for every
  // planner (STOMP's own initial trajectory).
  bool starting_paths = true;
  std::vector<double> via_rises_m = {0.15, 0.30};
  bool stop_at_first_solution = false;  // the anytime OMPL planners stop at their first solution,
                                        // STOMP at its first valid trajectory
  bool smooth = true;  // ShortcutPath on every planner's path, STOMP's included
  uint64_t seed = 1;   // STOMP's rollouts, the OMPL planners' streams and the shortcuts
  StompConfig stomp;   // its seed is taken from `seed`
};

/// Via points along the straight line of frame 0 (the TCP) from start to goal: `points` poses
/// evenly spaced (rotation by slerp), each solved by the IK from the joint-space line; those out
/// of reach are left out. Errors: none in reach.
Expected<std::vector<VecX>> StraightTcpPath(const CollisionWorld& world, const VecX& start, const VecX& goal,
                                            int points);

/// Via points for an initial trajectory that lifts first: frame 0 (the TCP) straight above the
/// start, then turned half-way about the base's z axis as the arm turns (the first joint's turn
/// when it is a hinge about base z, else the TCP's change of bearing), at the mean radius; both `rise_m` above the higher end, each solved by the IK (distance to the previous).
/// Errors: no IK solution, or a via point in collision.
Expected<std::vector<VecX>> RaisedPath(const CollisionWorld& world, const VecX& start, const VecX& goal, double rise_m);

/// The planner named `name` on `world`, within the chain's joint limits. The world is borrowed
/// and must outlive the planner; what is attached or mapped when it is called is what it avoids.
/// Every planner's path passes options.validity; STOMP's cost is the clearance (capped at twice
/// its margin). Errors: an unknown name (kNotFound, listing the known ones), an invalid validity
/// definition or budget (kInvalidArgument).
Expected<JointPlanner> MakeJointPlanner(const std::string& name, const CollisionWorld& world,
                                        const JointPlannerOptions& options = {});

}  // namespace restock
