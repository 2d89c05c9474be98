// Camera calibration from a reference object (paper, section 2.1): a box whose pose in the robot
// base frame is known is seen by the camera; three of its faces, fitted as planes in the camera
// frame, give the rotation (their normals) and the corner where they meet gives the translation,
// so X_BC = X_B,object * (X_C,object)^-1.
#pragma once

#include <cstdint>

#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace restock {

/// The reference box: its full extents and its pose in the base frame (origin at the centre of its
/// base, z up, as every product here).
struct ReferenceBox {
  Vec3 size = Vec3::Zero();
  Pose X_BO = Pose::Identity();
};

struct CalibrationConfig {
  double plane_inlier_m = 0.00125;  // ours: under 3 sigma of the tray camera's noise at 0.5 m, so edge and flying pixels stay out
  int ransac_iterations = 500;    // ours
  int min_face_points = 60;       // ours: a top face seen from the low tray camera is small
  double crop_margin_m = 0.06;    // ours: points kept around the box's expected place; covers a
                                  // nominal pose some 5 cm and 5 degrees off
  // Ours: the deck the box stands on, fitted within this distance of the box's base (outside its
  // footprint and margin) and within deck_band_m of its height by the faces' first estimate, gives
  // the box's up direction and base height from far more points than its small, steeply seen top.
  // 0: off.
  double deck_radius_m = 0.25;
  double deck_band_m = 0.01;
  uint64_t seed = 7;
};

struct Calibration {
  Pose X_BC = Pose::Identity();
  int faces_used = 0;  // 3: top and two sides
  bool deck_used = false;  // the deck around the box was fitted too
};

/// Estimates the camera pose from a cloud in the camera frame. `X_BC_nominal` is the installer's
/// rough mounting pose (a few cm and degrees off is fine): it finds the box in the cloud and tells
/// the faces apart. Errors: too few points near the box, fewer than three faces found.
Expected<Calibration> CalibrateCamera(const PointCloud& cloud_C, const ReferenceBox& box, const Pose& X_BC_nominal,
                                      const CalibrationConfig& config = {});

}  // namespace restock
