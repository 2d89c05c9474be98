// The shelf-refill task's judge (never used by core/): from ground truth after a product
// has settled, whether its placement succeeded, and for a failed target the one cause, in the
// order the task meets it. Pure functions on plain facts, so that tests can hand-make placements.
#pragma once

#include <string>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/control/executor.h"

namespace restock {

/// A contact of the arm, the gripper or the held product with a fixture or a stocked product above
/// this force is a collision [N] (ours: about what slides the lightest set-2 packet, G, 0.1 kg at
/// mu 0.6; a lighter brush moves nothing).
constexpr double kPressThresholdN = 0.5;

/// The success criteria (docs/task.md), each named in the verdict when it fails.
struct PlacementCriteria {
  double upright_deg = 10;        // the product's up axis within this of the vertical
  double position_m = 0.02;       // its base centre within this (horizontally) of the target
  double rest_height_m = 0.005;   // its base within this of the target board's top: resting on it
  double others_moved_m = 0.01;   // every other product moved less than this
  double press_n = kPressThresholdN;
};

/// One other product's displacement since this target's turn began.
struct ProductMove {
  std::string instance;
  double moved_m = 0;
};

/// What the judge reads about one placement once the product has settled.
struct PlacementFacts {
  Pose X_BO = Pose::Identity();       // the product's final pose, base frame (origin at its base centre)
  Vec3 target_B = Vec3::Zero();       // where its base centre should stand
  double board_top_z = 0;             // the target board's top surface
  std::vector<ProductMove> others;    // every other product
  double peak_press_n = 0;            // largest contact force of the robot or held product on a
                                      // fixture or stock, over the whole turn
};

struct PlacementVerdict {
  bool success = false;
  std::string failed;                 // the first criterion that failed: "press", "others_moved",
                                      // "rest", "upright", "position"; empty on success
  double position_error_m = 0, tilt_deg = 0, height_above_board_m = 0;
  double max_other_moved_m = 0;
  std::string most_moved;             // the instance that moved most
};

/// Judges a placement. Preconditions (RestockError): finite pose, target and forces.
PlacementVerdict JudgePlacement(const PlacementFacts& facts, const PlacementCriteria& criteria = {});

/// Why a target failed (kNone: it succeeded).
enum class FailureCause {
  kNone,
  kNotRecognized,  // no cluster, or the wrong product's
  kNotLocalized,   // the right cluster, but the pose was off the gripper's tolerance and the grasp missed
  kNoGrasp,        // no feasible grasp or IK for it
  kNoPlan,         // a grasp, but no collision-free plan (or a plan the backend refused)
  kCollision,      // the robot or the held product pressed a fixture or stock, or was blocked
  kSlipped,        // placed wrong because the product moved in the grasp
  kDropped,        // the product left the gripper before the place
  kMisplaced,      // any other failed placement
  kTimeout,        // the turn ran past its time budget
  kLinkLost,       // the backend stopped answering or read garbage
  kNotTried,       // never tried: an earlier turn stopped the run (a failure of the run)
};
const char* ToString(FailureCause cause);

/// Everything the task learned about one target, from perception to the settled placement.
struct TargetFacts {
  bool recognized = false;       // the recognizer returned a cluster for the target
  bool right_cluster = false;    // and ground truth says it is the target's
  bool localized = false;        // and the pose is within the gripper's tolerance (sim/judge/scoring.h)
  enum class PlanFailure { kNone, kNoGrasp, kNoPlan } plan_failure = PlanFailure::kNone;
  bool executed = false;         // the executor ran
  ExecutionStop stop = ExecutionStop::kCompleted;
  bool timed_out = false;
  double peak_press_n = 0;          // as PlacementFacts::peak_press_n, also when the run stopped early
  double slip_m = 0, slip_deg = 0;  // how far it moved in the grasp from the lift to the release
  PlacementVerdict verdict;         // judged when the executor completed
};

/// Slip in the grasp beyond these makes a failed placement "slipped" (ours: half the position
/// and upright tolerances).
struct SlipCriteria {
  double slip_m = 0.01;
  double slip_deg = 5;
};

/// A drop, as the task's judge and the grasp benchmark both count one: the product left the
/// gripper before the place (the executor lost the grasp, or never made contact).
inline bool IsDrop(ExecutionStop stop) { return stop == ExecutionStop::kGraspLost || stop == ExecutionStop::kNoContact; }

/// The one cause of a failed target, in the order the task meets it: perception, planning, the
/// link, a collision, the grasp, the placement.
FailureCause AssignCause(const TargetFacts& facts, const PlacementCriteria& criteria = {},
                         const SlipCriteria& slip = {});

}  // namespace restock
