// The pictures `restock render` writes of what a cell's sensors see: the depth range to colour,
// the ground-truth segmentation with its legend, the tray cloud in the base frame and the gripper's
// proximity rays.
#pragma once

#include <utility>

#include "core/geometry/camera.h"
#include "core/viz/picture.h"
#include "sim/cell/mujoco_backend.h"

namespace restock {

/// Depth-picture range from the 1st and 99th percentiles of the valid depths, rounded to 5 cm.
std::pair<double, double> DepthRange(const DepthImage& depth);

/// Each product instance in its label colour, other bodies grey, with a legend of the instances.
Image SegmentationPicture(const World& world, const SegmentationImage& seg);

/// The base-frame cloud seen from above and in front of the tray, coloured by height, with the
/// base frame's axes.
Image CloudPicture(const PointCloud& cloud_B, const FixtureLayout& layout);

/// The gripper from the side with its four proximity rays drawn: green hit, grey out of range.
Image ProximityPicture(MujocoBackend& backend, const ProximityReading& prox);

}  // namespace restock
