// Plain data passed between the stages of the hybrid recognition pipeline (paper, section 2.3.3).
// PCL stays inside the stages' source files; these types are what callers see.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "core/geometry/camera.h"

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

/// Where a scene was seen from and, when its depth frame is at hand, what the camera saw: the
/// judge of whether a model point placed in the scene should have been seen. It should when it
/// faces the camera and, given the frame, is not behind a surface the camera saw nearer by more
/// than `occlusion_margin_m` (ours; off the image or where the frame has no depth counts as
/// seen, so a pose cannot hide its misfit off the frame's edge or in a shadow band). Scores
/// neither require nor credit the other points, so a partly hidden product is not penalised for
/// its hidden part, while a model sticking out into space the camera saw through still is.
struct Viewpoint {
  std::optional<Eigen::Vector3f> position;  // camera centre in the scene's frame; none: all count
  std::shared_ptr<const DepthImage> depth;  // the organized frame the scene came from, or none
  Eigen::Isometry3f X_CS = Eigen::Isometry3f::Identity();  // scene frame to camera optical frame
  float occlusion_margin_m = 0.02f;
  // The plane the products stand on (stage 2: unit normal up, n.p + d = 0), when the scene has one:
  // where resting-pose starts put a product (core/perception/resting_poses.h).
  std::optional<Eigen::Vector4f> support_plane;

  Viewpoint() = default;
  Viewpoint(std::nullopt_t) {}                                           // NOLINT: no viewpoint
  Viewpoint(const Eigen::Vector3f& camera) : position(camera) {}         // NOLINT: a bare centre
  Viewpoint(const std::optional<Eigen::Vector3f>& camera) : position(camera) {}  // NOLINT

  /// What a model point placed at `point` with outward `normal` would have been to the camera.
  enum class Seen { kBackFacing, kHidden, kExpected };
  Seen Classify(const Eigen::Vector3f& point, const Eigen::Vector3f& normal) const {
    if (!position) return Seen::kExpected;
    if (!SeenFrom(*position, point, normal)) return Seen::kBackFacing;
    if (!depth) return Seen::kExpected;
    const Eigen::Vector3f q = X_CS * point;
    if (!(q.z() > 0)) return Seen::kHidden;
    const CameraIntrinsics& K = depth->intrinsics;
    const double u = std::floor(K.fx * q.x() / q.z() + K.cx), v = std::floor(K.fy * q.y() / q.z() + K.cy);
    // Out of the frame counts as seen: a pose hanging out of the image earns nothing for it.
    if (!(u >= 0 && v >= 0 && u < K.width && v < K.height)) return Seen::kExpected;
    // No depth counts as seen too: the shadow and veil bands beside a silhouette are where a
    // model too large for its cluster would stick out, and they must not excuse it.
    const float seen = depth->at(static_cast<int>(u), static_cast<int>(v));
    return std::isfinite(seen) && seen < q.z() - occlusion_margin_m ? Seen::kHidden : Seen::kExpected;
  }
  bool Expects(const Eigen::Vector3f& point, const Eigen::Vector3f& normal) const {
    return Classify(point, normal) == Seen::kExpected;
  }
};

/// The share of a model's expected points that a cluster explains, `hits` of `expected`, the
/// denominator never below half of the `facing` points (ours): a pose that would be mostly hidden
/// cannot earn a full score from the little of it that shows.
inline double VisibleFitness(size_t hits, size_t expected, size_t facing) {
  const double denominator = std::max<double>(static_cast<double>(expected), 0.5 * static_cast<double>(facing));
  return denominator > 0 ? static_cast<double>(hits) / denominator : 0.0;
}

}  // namespace restock
