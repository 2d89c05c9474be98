#include "core/backend/robot_backend.h"

#include <cmath>
#include <sstream>

namespace restock {

Status ValidateJointCommand(const BackendInfo& info, const JointCommand& command,
                            const std::vector<double>* previous) {
  const size_t n = info.joints.size();
  if (command.position_rad.size() != n) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "joint command has " + std::to_string(command.position_rad.size()) +
                         " positions, the arm has " + std::to_string(n) + " joints");
  }
  // Speeds up to 0.1% over a limit pass, so rounding in an interpolated trajectory is no fault.
  for (size_t i = 0; i < n; ++i) {
    const JointInfo& j = info.joints[i];
    const double q = command.position_rad[i];
    std::ostringstream why;
    if (!std::isfinite(q)) {
      why << "joint " << j.name << ": commanded position is not finite (" << q << ")";
    } else if (q < j.lower_rad - 1e-9 || q > j.upper_rad + 1e-9) {
      why << "joint " << j.name << ": commanded position " << q << " rad is outside ["
          << j.lower_rad << ", " << j.upper_rad << "]";
    } else if (previous && previous->size() == n) {
      const double speed = std::fabs(q - (*previous)[i]) / info.command_period_s;
      if (speed > j.max_velocity_rad_s * 1.001)
        why << "joint " << j.name << ": step to " << q << " rad needs " << speed
            << " rad/s, over the limit of " << j.max_velocity_rad_s << " rad/s";
    }
    if (!why.str().empty()) return MakeError(ErrorCode::kInvalidArgument, why.str());
  }
  return Status::Ok();
}

Status ValidateGripperCommand(const BackendInfo& info, const GripperCommand& command) {
  if (command.mode == GripperCommand::Mode::kOpening &&
      !(command.opening_m >= 0 && command.opening_m <= info.gripper_max_opening_m))
    return MakeError(ErrorCode::kInvalidArgument, "gripper opening " + std::to_string(command.opening_m) +
                                                      " m is outside [0, " + std::to_string(info.gripper_max_opening_m) + "]");
  if (command.mode == GripperCommand::Mode::kForce && !(command.force_n >= 0 && command.force_n <= info.gripper_max_force_n))
    return MakeError(ErrorCode::kInvalidArgument, "grasp force " + std::to_string(command.force_n) + " N is outside [0, " +
                                                      std::to_string(info.gripper_max_force_n) + "]");
  return Status::Ok();
}

}  // namespace restock
