// The OctoMap of section 3.3 from a depth camera behind the backend interface: capture, deproject,
// move into the base frame with the camera's mounting pose, thin to one point per cell, and insert
// into the collision world without the robot's own points. Works the same on a real robot.
#pragma once

#include <string>

#include "core/backend/robot_backend.h"
#include "core/planning/collision_world.h"

namespace restock {

struct CameraOctomapConfig {
  double resolution_m = 0.02;     // ours: a fifth of the 0.1 m gaps the arm passes through
  double robot_padding_m = 0.03;  // ours: covers the camera's mounting error and the depth noise
  double max_range_m = 3.0;       // ours: farther points are the room, not the workspace
};

/// Captures `camera` and replaces the world's OctoMap with its cloud, the robot being at q.
/// Returns the points inserted. Errors: an unknown camera, a lost link, an all-NaN frame.
Expected<size_t> UpdateOctomapFromCamera(CollisionWorld& world, RobotBackend& backend, const std::string& camera,
                                         const VecX& q, const CameraOctomapConfig& config = {});

}  // namespace restock
