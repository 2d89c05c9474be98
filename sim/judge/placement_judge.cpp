#include "sim/judge/placement_judge.h"

#include <cmath>

namespace restock {
namespace {

void CheckFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) ThrowInvalid("placement judge: " + what + " is not finite");
}

}  // namespace

PlacementVerdict JudgePlacement(const PlacementFacts& f, const PlacementCriteria& c) {
  if (!f.X_BO.matrix().allFinite()) ThrowInvalid("placement judge: the product's pose is not finite");
  if (!f.target_B.allFinite()) ThrowInvalid("placement judge: the target point is not finite");
  CheckFinite(f.board_top_z, "board_top_z");
  CheckFinite(f.peak_press_n, "peak_press_n");
  PlacementVerdict v;
  const Vec3 base = f.X_BO.translation();
  v.position_error_m = (base - f.target_B).head<2>().norm();
  v.height_above_board_m = base.z() - f.board_top_z;
  v.tilt_deg = std::acos(std::clamp(f.X_BO.linear().col(2).z(), -1.0, 1.0)) * 180 / M_PI;
  for (const ProductMove& m : f.others) {
    CheckFinite(m.moved_m, "the motion of '" + m.instance + "'");
    if (m.moved_m > v.max_other_moved_m) {
      v.max_other_moved_m = m.moved_m;
      v.most_moved = m.instance;
    }
  }
  // The robot's conduct first, then where the product stands.
  if (f.peak_press_n > c.press_n) v.failed = "press";
  else if (v.max_other_moved_m >= c.others_moved_m) v.failed = "others_moved";
  else if (std::fabs(v.height_above_board_m) > c.rest_height_m) v.failed = "rest";
  else if (v.tilt_deg > c.upright_deg) v.failed = "upright";
  else if (v.position_error_m > c.position_m) v.failed = "position";
  v.success = v.failed.empty();
  return v;
}

const char* ToString(FailureCause cause) {
  switch (cause) {
    case FailureCause::kNone: return "none";
    case FailureCause::kNotRecognized: return "not_recognized";
    case FailureCause::kNotLocalized: return "not_localized";
    case FailureCause::kNoGrasp: return "no_grasp";
    case FailureCause::kNoPlan: return "no_plan";
    case FailureCause::kCollision: return "collision";
    case FailureCause::kSlipped: return "slipped";
    case FailureCause::kDropped: return "dropped";
    case FailureCause::kMisplaced: return "misplaced";
    case FailureCause::kTimeout: return "timeout";
    case FailureCause::kLinkLost: return "link_lost";
    case FailureCause::kNotTried: return "not_tried";
  }
  return "unknown";
}

FailureCause AssignCause(const TargetFacts& f, const PlacementCriteria& c, const SlipCriteria& slip) {
  using Plan = TargetFacts::PlanFailure;
  const bool completed = f.executed && f.stop == ExecutionStop::kCompleted && !f.timed_out;
  if (completed && f.verdict.success) return FailureCause::kNone;
  // Perception: no cluster or the wrong one; the right one at a pose the gripper cannot take.
  if (!f.recognized || !f.right_cluster) return FailureCause::kNotRecognized;
  if (!f.localized) return FailureCause::kNotLocalized;
  // Planning; a set point the backend refuses is the plan's fault too.
  if (f.plan_failure == Plan::kNoGrasp) return FailureCause::kNoGrasp;
  if (f.plan_failure == Plan::kNoPlan || !f.executed || f.stop == ExecutionStop::kCommandRejected)
    return FailureCause::kNoPlan;
  // Execution: a press (or an arm blocked off its set points), then what ended it early.
  if (f.peak_press_n > c.press_n || f.stop == ExecutionStop::kTrackingError) return FailureCause::kCollision;
  if (f.stop == ExecutionStop::kLinkLost || f.stop == ExecutionStop::kBadReading) return FailureCause::kLinkLost;
  if (f.timed_out) return FailureCause::kTimeout;
  if (IsDrop(f.stop)) return FailureCause::kDropped;
  // Completed but placed wrong: moved in the grasp, or otherwise.
  if (f.slip_m > slip.slip_m || f.slip_deg > slip.slip_deg) return FailureCause::kSlipped;
  return FailureCause::kMisplaced;
}

}  // namespace restock
