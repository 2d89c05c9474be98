// Stages 1-3 of the hybrid pipeline (paper, section 2.3.3): PassThrough filtering, support-plane
// segmentation with normals, and Euclidean cluster extraction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/perception/pipeline_config.h"

namespace restock {

using Points = std::vector<Eigen::Vector3f>;

/// 1. The finite points of `cloud` inside the configured box (in the cloud's own frame).
/// Errors: no finite point at all; no point inside the box.
Expected<Points> PassThrough(const PointCloud& cloud, const PassThroughConfig& config);

/// 2. The dominant plane and what stands on it.
struct PlaneSegmentation {
  Eigen::Vector4f coefficients;  // n.x + d = 0 with |n| = 1, n pointing towards `up`
  size_t inlier_count = 0;
  Points above;                  // points more than above_plane_m on the `up` side
};

/// Fits the support plane with normals from k neighbours (SACSegmentationFromNormals). `up` is a
/// direction known to leave the support (base z, or towards the camera). Errors: too few points,
/// no plane found.
Expected<PlaneSegmentation> SegmentPlane(const Points& points, const PlaneConfig& config,
                                         const Eigen::Vector3f& up, uint64_t seed);

/// 3. Euclidean clusters of at least min_points, largest first. Errors: none found.
Expected<std::vector<Points>> ExtractClusters(const Points& points, const ClusterConfig& config);

}  // namespace restock
