// The rigid symmetries of a product's shape, so that a pose perception returns (which may be any
// of the equivalent ones: a box found upside down looks the same) can be judged or made upright.
#pragma once

#include <vector>

#include "core/catalog/product_catalog.h"

namespace restock {

/// The rotations (signed axis permutations, not the identity) that map a box of these extents
/// onto itself about its centre; extents equal within 1 mm count as equal.
std::vector<Mat3> BoxSymmetries(const Vec3& size);

/// Among the poses equivalent to X_BO under the product's symmetry (a box's group; the half turn
/// of a plain cylinder), the one whose z axis points most nearly up; rotations are about the
/// bounding box's centre, so the product occupies the same space. Products without symmetry,
/// and axisymmetric ones whose ends differ, are returned as given.
Pose UprightEquivalent(const ProductSpec& spec, const Pose& X_BO);

}  // namespace restock
