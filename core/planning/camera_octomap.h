// The OctoMap of section 3.3 from a depth camera behind the backend interface: capture, deproject,
// move into the base frame with the camera's mounting pose, thin to one point per cell, and insert
// into the collision world without the robot's own points. Works the same on a real robot.
#pragma once

#include <string>
#include <vector>

#include "core/backend/robot_backend.h"
#include "core/catalog/product_catalog.h"
#include "core/planning/collision_world.h"

namespace restock {

/// A box of space whose points stay out of the map (the product about to be grasped: the planner
/// would otherwise see it as an obstacle the fingers must not touch).
struct LeftOutBox {
  Pose X_BK = Pose::Identity();    // the box's centre and axes in the base frame
  Vec3 half_extents = Vec3::Zero();
};

/// The bounding box of a product at X_BO, grown by `padding_m` on every side.
LeftOutBox AroundProduct(const ProductSpec& spec, const Pose& X_BO, double padding_m);

struct CameraOctomapConfig {
  double resolution_m = 0.01;     // ours: at 0.02 a neighbour's image stood up to a cell proud of it
                                  // and no grasp between tray products planned (bench task seed 108)
  double robot_padding_m = 0.03;  // ours: covers the camera's mounting error and the depth noise
  double robot_depth_padding_m = 0.06;  // ours: along the ray, 4 sigma of the workspace camera's
                                        // depth noise at the arm (2.1 m) at twice its nominal
                                        // noise (the randomised scenes' worst; bench task
                                        // randomised seed 13322: K's grasps blocked by the
                                        // arm's own image before it)
  double fixture_padding_m = 0.04;  // ours: 2.5 sigma of the Kinect-like depth noise at 2.5 m
  double max_range_m = 3.0;       // ours: farther points are the room, not the workspace
  int speckle_max_px = 20;        // ours: flying-pixel regions up to this size are dropped first
  double speckle_jump_m = 0.03;   // ours: the Kinect-like camera's noise is 4 mm at 1.6 m
  std::vector<LeftOutBox> left_out;
  // Scans of other sensors inserted with this camera's, thinned and left out alike: the tray
  // camera's products, which the workspace camera may not see (a dark box returns no depth).
  std::vector<SensorScan> also;
};

/// Captures `camera` and replaces the world's OctoMap with its cloud and `config.also`, the robot
/// being at q.
/// Returns the points inserted. Errors: an unknown camera, a lost link, an all-NaN frame.
Expected<size_t> UpdateOctomapFromCamera(CollisionWorld& world, RobotBackend& backend, const std::string& camera,
                                         const VecX& q, const CameraOctomapConfig& config = {});

}  // namespace restock
