// Joint-space planners by name behind one signature, so the task planner, `restock plan` and the
// planning benchmark swap STOMP and the eleven OMPL planners freely (OMPL's Planner idea).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "core/planning/ompl_planners.h"
#include "core/planning/stomp.h"

namespace restock {

/// A joint-space planner from start to goal: waypoints from start to goal, or why not.
using JointPlanner = std::function<Expected<std::vector<VecX>>(const VecX& start, const VecX& goal)>;

/// Every planner name: "STOMP", then OmplPlannerNames() ("BKPIECE", ..., "TRRT").
std::vector<std::string> JointPlannerNames();

/// Whether `name` is a planner; the error (kNotFound) lists the known ones.
Status CheckPlannerName(const std::string& name);

struct JointPlannerOptions {
  StompConfig stomp;
  // STOMP starts from the straight joint line; if that fails, from the TCP's straight line
  // (StraightTcpPath), then from a path lifted by each of these heights first (RaisedPath); the
  // iterations shared equally (ours).
  std::vector<double> stomp_via_rises_m = {0.15, 0.30};
  OmplOptions ompl;
  double ompl_margin_m = 0.005;  // OMPL's states keep this clearance but near the ends (ours: its
                                 // motion checks are sparse; STOMP gets its margin from its cost)
};

/// Via points along the straight line of frame 0 (the TCP) from start to goal: `points` poses
/// evenly spaced (rotation by slerp), each solved by the IK from the joint-space line; those out
/// of reach are left out. Errors: none in reach.
Expected<std::vector<VecX>> StraightTcpPath(const CollisionWorld& world, const VecX& start, const VecX& goal,
                                            int points);

/// Via points for an initial trajectory that lifts first: frame 0 (the TCP) straight above the
/// start, then turned half-way about the base's z axis as the first joint turns, at the mean
/// radius; both `rise_m` above the higher end, each solved by the IK (distance to the previous).
/// Errors: no IK solution, or a via point in collision.
Expected<std::vector<VecX>> RaisedPath(const CollisionWorld& world, const VecX& start, const VecX& goal, double rise_m);

/// The planner named `name` on `world`, within the chain's joint limits. The world is borrowed
/// and must outlive the planner; what is attached or mapped when it is called is what it avoids.
/// STOMP plans on the clearance (capped at twice its margin), the OMPL planners on states with
/// `ompl_margin_m` of clearance. Errors: an unknown name (kNotFound, listing the known ones).
Expected<JointPlanner> MakeJointPlanner(const std::string& name, const CollisionWorld& world,
                                        const JointPlannerOptions& options = {});

}  // namespace restock
