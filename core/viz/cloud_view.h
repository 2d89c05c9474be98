// Pictures of point clouds from a virtual camera: layers of points, each in one colour (or coloured
// per point), drawn with a z-buffer. Used by every verb that shows clouds.
#pragma once

#include <string>
#include <vector>

#include "core/viz/picture.h"

namespace restock {

/// One set of points drawn in one colour.
struct CloudLayer {
  std::vector<Eigen::Vector3f> points;
  Rgb colour{0, 0, 0};
};

/// The layers seen from `eye` looking at `target` (both in the points' frame), with a title.
Image ViewClouds(const std::vector<CloudLayer>& layers, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                 const std::string& title, int width = 960, int height = 720, int point_radius_px = 1);

/// The centroid of the finite points (zero when there are none).
Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3f>& points);

}  // namespace restock
