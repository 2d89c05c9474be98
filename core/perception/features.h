// Stages 4-6 of the hybrid pipeline (paper, section 2.3.3): Moving Least Squares smoothing,
// VoxelGrid downsampling to a common density, and FPFH descriptors; applied alike to scene clusters
// and PC-models.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/common/expected.h"
#include "core/perception/perception_types.h"
#include "core/perception/pipeline_config.h"

namespace restock {

/// 4. MLS: smoothed points with normals. Normals agree with the input's where it has them (a
/// PC-model's outward normals), otherwise they face `viewpoint` (the camera, for a cluster).
Expected<OrientedCloud> SmoothMls(const OrientedCloud& input, const MlsConfig& config,
                                  const std::optional<Eigen::Vector3f>& viewpoint);

/// 5. VoxelGrid: one point per occupied leaf (centroid, averaged normal).
OrientedCloud Downsample(const OrientedCloud& input, const VoxelConfig& config);

/// 6. FPFH descriptors of every point. Errors: empty cloud, missing normals.
Expected<DescribedCloud> DescribeFpfh(const OrientedCloud& input, const FpfhConfig& config);

/// Stages 4-6 in order, as both clusters and models go through them.
Expected<DescribedCloud> PrepareForMatching(const OrientedCloud& input, const PipelineConfig& config,
                                            const std::optional<Eigen::Vector3f>& viewpoint);

}  // namespace restock
