// The planner's collision world for a simulated scene: the arm's chain and collision shapes and the
// static fixtures, all read from the compiled model, so the planner sees the geometry the physics
// uses. Products are not fixtures: the planner learns them from the workspace camera (OctoMap).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "core/common/expected.h"
#include "core/planning/camera_octomap.h"
#include "core/planning/collision_world.h"
#include "core/planning/task_planner.h"
#include "core/perception/recognizer.h"
#include "sim/sensors/ground_truth.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/world/world.h"

namespace restock {

constexpr double kTimeToFullSpeedS = 0.5;     // ours: accelerations reach full speed in 0.5 s
constexpr double kPlaceSideClearance = 0.02;  // ours: a place keeps 2 cm from its neighbours
constexpr double kPlaceDepth = 0.15;          // ours: places stand 15 cm behind the shelf front, as stocked ones
constexpr double kCarriedTiltDeg = 180;       // ours: no bound on how far the carry leans the product
                                              // (30 and 60 deg placed fewer: docs/benchmarks_history.md)
constexpr double kCarriedHoldN = 0.6 * 40;    // ours: the carry's weight asks each pad at most the carry
                                              // timing's usable share of the gripper's 40 N, or what the
                                              // grasp itself asks if more (docs/planning.md, hold bound)

/// The task's planner options: a seed and budget, and a carry that keeps the product within
/// `carried_tilt_deg` of upright (180: no bound) and its weight where the pads hold it
/// (kCarriedHoldN; docs/planning.md).
JointPlannerOptions TaskPlannerOptions(uint64_t seed, const BudgetSpec& budget, double carried_tilt_deg = kCarriedTiltDeg);

/// The robot's chain from its base to its TCP with the flange and the proximity sensors (the
/// frames the planner and the reactive controller use), as the robot description names them.
Expected<SerialChain> ArmChain(const World& world);

/// The arm's collision geometry with the fingers open (as every plan begins, whatever they hold
/// now) and the description's self-collision exclusion.
Expected<RobotGeometry> ArmGeometry(const World& world, const SerialChain& chain);

/// Every collision geom fixed to the world body (tray, shelf, pedestal) as a base-frame shape; the
/// floor plane becomes a 10 cm slab under it. Errors name a geom of an unsupported type.
Expected<std::vector<CollisionShape>> StaticFixtures(const World& world);

/// The collision world of the scene: the arm (at its configuration in `world` for the fingers)
/// and the static fixtures; no OctoMap yet.
Expected<CollisionWorld> SceneCollisionWorld(const World& world);

/// Every product `include` accepts, as a box fixture at its true pose grown by `padding_m` on every
/// side: for benchmarks that plan or judge with what is there rather than what a camera makes of it.
void AddTrueProductBoxes(CollisionWorld& collision, const World& world,
                         const std::function<bool(const ProductTruth&)>& include, double padding_m = 0);

/// The stock the scenario marks `unmapped`, as boxes around its true poses grown by `padding_m`:
/// what the workspace camera's map leaves out (the simulator's stand-in for stock it misses).
std::vector<LeftOutBox> UnmappedStock(const World& world, double padding_m);

constexpr double kLeftOutPadding = 0.04;      // ours: the target's box left out of the OctoMap, grown 4 cm (2.5 sigma of the depth noise)

/// The scene's collision world (fixtures from the model) with the OctoMap of the scenario's
/// `workspace` camera and the scans in `also` (the tray camera's products), the products in
/// `left_out` and the scenario's unmapped stock cut out of it. Without a workspace camera the
/// map stays empty and a note says so. Throws RestockError on a failed capture.
CollisionWorld MappedCollisionWorld(MujocoBackend& backend, const std::vector<LeftOutBox>& left_out,
                                    size_t* octomap_points = nullptr, const std::vector<SensorScan>& also = {});
/// The same from the cell's description `cell` (the fixtures and the unmapped stock) and any
/// backend's camera and joints: what a run over a remote link maps with.
CollisionWorld MappedCollisionWorld(const World& cell, RobotBackend& robot, const std::vector<LeftOutBox>& left_out,
                                    size_t* octomap_points = nullptr, const std::vector<SensorScan>& also = {});

/// The tray camera's view of the products for the map: every cluster's points (base frame, the
/// calibrated camera's centre as the rays' origin), so that products the workspace camera
/// cannot see are obstacles too.
SensorScan TrayProductsScan(const SceneSegmentation& scene, const Pose& X_BC);

/// A task planned with seeded STOMP and timed at the controller's 50 Hz within the chain's limits
/// (kTimeToFullSpeedS): what the trials of the grasp and reactive benchmarks execute. STOMP plans
/// it collision-free with no margin and no shortcuts, as the task's plans were before their clearance margin (their fixture).
struct TimedTask {
  TaskPlan plan;
  TimedTaskPlan timed;
};
Expected<TimedTask> PlanTimedTask(CollisionWorld& world, const TaskRequest& request, uint64_t seed);

/// The arm's joint positions in the world now.
VecX ArmJoints(const World& world);

/// What the run asks the task planner for one target: take the product of `spec` from X_BO to
/// `place_B` on the shelf, approached along -x (into the shelf, which opens towards the robot),
/// from q_start with the robot description's TCP, the IK seeded by the scenario's seed. The reach
/// check asks the same, so that what it calls reachable is what the run plans.
TaskRequest ShelfTaskRequest(const World& world, const SerialChain& chain, const ProductSpec& spec, const Pose& X_BO,
                             const Vec3& place_B, const VecX& q_start);

/// The task's timing of `plan` for the product `spec`: the chain's limits (kTimeToFullSpeedS),
/// each phase's path (per segment or as one move, PathTiming::kShorter) timed as fast as they allow
/// (PathTiming::kTimeOptimal), each carrying phase timed so that the grasp holds the product at
/// the gripper's `gripper_max_force_n` (TimeCarry, core/planning/carry_timing.h), sampled at
/// 50 Hz. What `restock run` executes and `restock plan` reports. Errors: the held load or the
/// interpolation's.
Expected<TimedTaskPlan> TimeShelfTask(const SerialChain& chain, const ProductSpec& spec, const TaskPlan& plan,
                                      int tcp_frame, double gripper_max_force_n);

/// Puts the arm at q and recomputes every pose without stepping the physics (for pictures).
/// Precondition (checked, throws RestockError): q has one finite value per arm joint.
void ShowArmAt(World& world, const VecX& q);

/// A free stretch of a shelf board along y, between stocked products or a product and a side.
struct ShelfGap {
  double y_min = 0, y_max = 0;
  double width() const { return y_max - y_min; }
};

/// The free stretches of board `board`, from the stocked products' footprints (their bounding
/// boxes as placed), `also_taken` (products placed since) and the board's ends. Errors: no such
/// board.
Expected<std::vector<ShelfGap>> FreeShelfGaps(const World& world, int board,
                                              const std::vector<ShelfGap>& also_taken = {});

/// Where a product of footprint radius `radius_m` goes on board `board`, `depth_m` behind the
/// front: at `y` when given (an error if it overlaps a stocked product or a side, naming it), else
/// in the middle of the widest gap (an error when none is wide enough).
Expected<Vec3> ShelfPlacePoint(const World& world, int board, double radius_m, std::optional<double> y,
                               double depth_m = 0.15, const std::vector<ShelfGap>& also_taken = {});

/// Ground truth for the task benchmark's report (never used by the robot): whether any grasp the
/// planner would consider for the product at its true pose, and its pre-grasp `approach_m` back,
/// has an IK solution at all (collisions ignored), from the arm's configuration now. A product for
/// which this is false lies beyond the arm's reach, whatever the planning does.
bool WithinArmReach(const World& world, const std::string& instance, double approach_m = 0.10);

/// Where the next product goes when refilling a row: beside the one placed last (`also_taken`'s
/// last) while there is room, else beside a stocked product in the widest gap that has one at an
/// end (its lower end first), `radius_m` from its footprint; the middle of the widest gap when the
/// board holds nothing. Errors as ShelfPlacePoint.
Expected<Vec3> ShelfPlaceBesideStock(const World& world, int board, double radius_m, double depth_m,
                                     const std::vector<ShelfGap>& also_taken = {});

/// Where each product of `specs` goes on `board`, in that order, as a planogram gives each product
/// its facing: the row beside the stock (ShelfPlaceBesideStock, kPlaceDepth behind the front), each
/// footprint (FootprintRadius + kPlaceSideClearance) kept for its product whether or not the ones
/// before it are placed, so a target tried again after the others finds its place still free. A
/// product the row has no room for gets that error in its entry.
std::vector<Expected<Vec3>> RowPlaces(const World& world, int board, const std::vector<const ProductSpec*>& specs);

}  // namespace restock
