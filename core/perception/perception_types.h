// Plain data passed between the stages of the hybrid recognition pipeline (paper, section 2.3.3).
// PCL stays inside the stages' source files; these types are what callers see.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace restock {

/// Points with unit normals (equal sizes), in the frame the caller names.
struct OrientedCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // empty until a stage estimates them
  size_t size() const { return points.size(); }
};

/// A Fast Point Feature Histogram (Rusu et al. 2009): 3 x 11 bins.
using Fpfh = std::array<float, 33>;

/// A cloud with one FPFH descriptor per point: what OPRANSAC aligns.
struct DescribedCloud {
  OrientedCloud cloud;
  std::vector<Fpfh> features;  // (cloud.size()), set by the FPFH stage
};

/// True when a camera at `viewpoint` sees the surface at `point` with outward `normal` well
/// enough to sample it: within 72.5 deg of head-on (ours). Grazing faces yield few depth points,
/// so scores neither require nor credit them.
inline bool SeenFrom(const Eigen::Vector3f& viewpoint, const Eigen::Vector3f& point, const Eigen::Vector3f& normal) {
  const Eigen::Vector3f ray = viewpoint - point;
  return normal.dot(ray) > 0.3f * ray.norm() * normal.norm();
}

}  // namespace restock
