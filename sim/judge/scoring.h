// Scoring perception against the simulator's ground truth (never used by core/): which product a
// cluster is, pose errors that respect each product's symmetry, and whether an estimate is good
// enough for the 55 mm gripper to take the product.
#pragma once

#include <string>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/perception/segmentation.h"
#include "sim/sensors/ground_truth.h"

namespace restock {

/// The product instance a cluster belongs to: the one holding most of its points inside its
/// bounding box (5 mm margin), or -1 when no instance holds half of them.
int ClusterInstance(const Points& cluster_B, const std::vector<ProductTruth>& truths,
                    const std::vector<const ProductSpec*>& specs);

/// Pose error of an estimate X_BO_est of a product whose true pose is X_BO_true.
struct PoseError {
  double trans_m = 0;        // distance between the estimated and true centroids
  double horizontal_m = 0;   // its part in the base xy plane
  double vertical_m = 0;
  double rot_deg = 0;        // smallest rotation to the truth modulo the product's symmetry
  double yaw_deg = 0;        // the same about the vertical only (box: modulo 180 deg)
  double tilt_deg = 0;       // between the true and estimated upright axes (modulo symmetry)
};
/// Box: the rotations that map its extents onto themselves (half turns about its axes, quarter
/// turns about an axis whose two cross extents are equal); axisymmetric: any turn about the
/// axis (and upside down, for a plain cylinder); none: no symmetry.
PoseError ComputePoseError(const ProductSpec& spec, const Pose& X_BO_true, const Pose& X_BO_est);

/// Gripper tolerance for an upright product (docs/perception.md): the fully open gripper
/// (55 mm) centred on the estimate must still span it. The horizontal error e leaves
/// 55 mm - 2e across; the product's across-width at yaw error t is w cos t + l sin t (boxes;
/// its diameter for axisymmetric products); vertically the 25 mm pad tolerates +-20 mm; the
/// upright axis must be within 5 deg.
struct GraspTolerance {
  double opening_m = 0.055;
  double vertical_m = 0.020;
  double tilt_deg = 5.0;
};
bool Localized(const ProductSpec& spec, const PoseError& e, const GraspTolerance& tol = {});

/// True when the gripper can take the product upright at all (narrower than the opening).
bool Graspable(const ProductSpec& spec, const GraspTolerance& tol = {});

}  // namespace restock
