// The five task phases of section 3.3: pre-grasp, grasp, manipulation (carry to the shelf target),
// release, retreat, each planned from the pose perception returned. Free motions go through a
// joint-space planner (STOMP by default); the short approach and retreat moves are straight in
// joint space between IK solutions chosen near each other, checked for collisions densely.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "core/planning/grasp_planner.h"

namespace restock {

/// A joint-space planner from start to goal in the world (STOMP, an OMPL planner, ...).
using JointPlanner = std::function<Expected<std::vector<VecX>>(const VecX& start, const VecX& goal)>;

struct TaskRequest {
  VecX q_start;
  ProductSpec product;
  Pose X_BO_product = Pose::Identity();  // where perception found it
  Vec3 place_point_B = Vec3::Zero();     // where the product's base centre must stand on the shelf
  Vec3 place_approach_B = -Vec3::UnitX(); // horizontal direction of the final move into the shelf
  double place_height_m = 0.005;         // released this far above its support (ours)
  int tcp_frame = 0;                     // the chain frame placed on the grasp frame
  double approach_m = 0.10;              // pre-grasp / pre-place stand-off along the approach (ours)
  double lift_m = 0.03;                  // lift before carrying (ours)
  double check_step_rad = 0.01;          // dense collision check of straight moves (ours)
};

struct TaskPhase {
  std::string name;             // "pre-grasp", "grasp", "manipulation", "release", "retreat"
  std::vector<VecX> waypoints;  // joint positions, from the previous phase's end
};

struct TaskPlan {
  GraspCandidate grasp;
  std::vector<TaskPhase> phases;
};

/// Plans the five phases. The carried product is attached to the world for the manipulation
/// phase and detached after. Errors name the phase that failed and why (no reachable grasp,
/// an IK failure, a collision on a straight move, the planner's own error).
Expected<TaskPlan> PlanTask(CollisionWorld& world, const TaskRequest& request, const JointPlanner& planner,
                            const GraspPlannerConfig& grasp_config = {});

}  // namespace restock
