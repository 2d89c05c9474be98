// The five task phases of section 3.3: pre-grasp, grasp, manipulation (carry to the shelf target),
// release, retreat, each planned from the pose perception returned. The two free motions go
// through a joint-space planner (STOMP by default); the approach, lift, release and retreat are
// straight lines of the TCP, solved by the IK every centimetre and checked densely.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "core/planning/grasp_planner.h"
#include "core/planning/joint_planners.h"
#include "core/planning/quintic_interpolation.h"

namespace restock {

struct TaskRequest {
  VecX q_start;
  ProductSpec product;
  Pose X_BO_product = Pose::Identity();  // where perception found it
  Vec3 place_point_B = Vec3::Zero();     // where the product's base centre must stand on the shelf
  Vec3 place_approach_B = -Vec3::UnitX(); // horizontal direction of the final move into the shelf
  double place_height_m = 0.005;         // released this far above its support (ours)
  int tcp_frame = 0;                     // the chain frame placed on the grasp frame
  double approach_m = 0.10;              // pre-grasp and retreat stand-off along the approach (ours)
  double place_approach_m = 0.10;        // pre-place stand-off along the place approach (ours)
  double lift_m = 0.05;                  // lift before carrying (ours)
  double preplace_rise_m = 0.02;         // the pre-place pose this much above the place (ours)
  double place_behind_front_m = 0;       // how far the place point lies behind the front of its row
                                         // along the place approach (0: not known). When known, the
                                         // pre-place and retreat stand-offs grow until the held
                                         // product's leading face stands `row_front_clearance_m` in
                                         // front of the row: the free carry then never sweeps along
                                         // the row, past stock the map may not show
  double row_front_clearance_m = 0.02;   // (ours: a product hangs a few mm off its place in the hand)
  double check_step_rad = 0.01;          // dense collision check of straight moves (ours)
  double link_fixture_margin_m = 0.005;  // straight moves keep the arm short of its hand this far
                                         // from every fixture (ours: the free motions' validity
                                         // margin; a 50 deg pitched release with the wrist 0 mm under
                                         // the board above pressed it at 200 N, bench task seed 13843)
  double cartesian_step_m = 0.01;        // straight TCP moves solved every centimetre (ours)
  double max_joint_step_rad = 0.25;      // a larger joint change per step is a singularity (ours)
  double held_margin_m = 0.003;          // the carried box is this much smaller on every side (ours)
  double grasp_inset_m = 0.003;          // the straight approach checked against the product's own
                                         // shape this far inside its surface (ours: the perceived
                                         // pose's error, 1-2 mm; the open fingers clear K by 2.5 mm)
  double carry_clearance_m = 0.01;       // for the free carry the box is this much larger on every
                                         // side, where its ends allow (ours: a grasped product sits a
                                         // few mm off its planned place in the hand)
  uint64_t ik_seed = 1;                  // the scattered IK seeds' random stream
  int free_motion_grasp_retries = 2;     // further grasps tried when a free motion fails (ours)
  bool avoid_target = true;              // the product's box (at X_BO_product) is an obstacle for the
                                         // pre-grasp pose and the free motion to it: the map has it
                                         // cut out, so without this the arm may sweep it away
};

/// The product's box where perception put it, as TaskRequest::avoid_target places it.
CollisionShape TargetObstacle(const TaskRequest& request);

/// How far back along the place approach the pre-place pose stands for the product placed at
/// X_BO_place: `place_approach_m`, or more when the row's front is known (place_behind_front_m),
/// so that the product's leading corner stands row_front_clearance_m in front of the row.
double PreplaceStandoff(const TaskRequest& request, const Pose& X_BO_place);

struct TaskPhase {
  std::string name;             // "pre-grasp", "grasp", "manipulation", "release", "retreat"
  std::vector<VecX> waypoints;  // joint positions, from the previous phase's end
  bool carrying = false;        // the product is held (manipulation, release)
  bool reaches_product = false; // the hand closes in on the product to grasp it (grasp): the
                                // reactive layer does not push it off the grasp pose
  bool sets_down = false;       // the held product is lowered onto its support (release): the
                                // executor opens where the support takes it
};

struct TaskPlan {
  GraspCandidate grasp;
  std::vector<TaskPhase> phases;
  CollisionShape carried;       // the product as held, in the TCP frame
  int carried_frame = 0;        // the chain frame holding it
};

/// Everything of the task but its two free motions: the grasp chosen and the straight TCP moves
/// between the key configurations (each a line of joint waypoints, checked densely).
struct TaskKeyframes {
  GraspCandidate grasp;
  std::vector<VecX> approach;  // pre-grasp to grasp
  std::vector<VecX> lift;      // grasp to lifted, carrying
  std::vector<VecX> release;   // pre-place to place, carrying
  std::vector<VecX> retreat;   // place to backed out, the product left
  CollisionShape carried;      // the product as held, in the TCP frame
  int carried_frame = 0;
  int candidate = 0;           // which grasp candidate (1-based, in GraspCandidates' order)
};

/// The key configurations of the task: the first grasp candidate after `first_candidate` whose
/// pre-grasp the IK reaches without collision, from which a straight approach reaches the grasp,
/// and after which the lift, the pre-place, the release and the retreat all plan. Errors name the
/// phase and why (a grasp planner failure lists every candidate's reason).
Expected<TaskKeyframes> PlanTaskKeyframes(CollisionWorld& world, const TaskRequest& request,
                                          const GraspPlannerConfig& grasp_config = {}, int first_candidate = 0);

/// Plans the five phases: the keyframes, then the planner from the start to the pre-grasp and,
/// the product attached, from the lift to the pre-place; each answer re-checked densely. When a
/// free motion fails, up to `free_motion_grasp_retries` later grasps are tried. Errors name the
/// phase that failed (for the first grasp tried) and why (no reachable grasp, an IK failure, a collision on a
/// straight move, the planner's own error, a planned path that grazes).
Expected<TaskPlan> PlanTask(CollisionWorld& world, const TaskRequest& request, const JointPlanner& planner,
                            const GraspPlannerConfig& grasp_config = {});

/// The lowest clearance of each phase on a dense re-check (steps of at most `step_rad` per
/// joint), with the carried product attached for the phases that carry it.
std::vector<double> PhaseClearances(CollisionWorld& world, const TaskPlan& plan, double step_rad = 0.01);

/// A plan timed for the controller: each phase a quintic from rest to rest (the gripper acts
/// between phases), sampled at a fixed period and laid end to end.
struct TimedTaskPlan {
  std::vector<QuinticTrajectory> phases;
  SampledTrajectory samples;         // every phase, back to back (a phase's first sample, equal to
                                     // the last one's end, is not repeated)
  std::vector<int> phase_of_sample;  // index into the plan's phases, per sample
  std::vector<double> slowdowns;     // per phase: its duration over the limits' timing of its path
                                     // by `timing` (1: not slowed for the grasp)
};

/// A carrying phase's path (a timing of it within the limits), retimed so that the grasp holds the
/// product (core/planning/carry_timing.h: TimeCarry).
using CarryTimingFn = std::function<Expected<QuinticTrajectory>(const QuinticTrajectory&)>;

/// Times every phase within `limits` (each phase's path by `timing`), retimes each carrying phase
/// by `carry_timing` (when given), and samples it at `period_s` (the controller's 50 Hz). Errors
/// come from the interpolation (limits, sizes) and name the phase.
Expected<TimedTaskPlan> TimeTaskPlan(const TaskPlan& plan, const MotionLimits& limits, double period_s = 0.02,
                                     const CarryTimingFn& carry_timing = nullptr,
                                     PathTiming timing = PathTiming::kPerSegment);

}  // namespace restock
