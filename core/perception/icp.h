// Stage 8: ICP refinement of the OPRANSAC coarse alignment (paper, section 2.3.3, Table 7).
#pragma once

#include <Eigen/Core>

#include "core/common/expected.h"
#include "core/perception/perception_types.h"
#include "core/perception/pipeline_config.h"

namespace restock {

struct IcpResult {
  Eigen::Matrix4f X_CM = Eigen::Matrix4f::Identity();  // refined model pose in the cluster's frame
  bool converged = false;
  double rms_m = 0;  // RMS distance of corresponding points after refinement
  int iterations = 0;
};

/// The side of `model` the view expects to see at pose X_CM: ICP's source (the hidden side has no
/// true partner in the cluster and would only pull the fit). The whole model when under 3 points show.
OrientedCloud VisibleSide(const OrientedCloud& model, const Eigen::Matrix4f& X_CM, const Viewpoint& view);

/// Refines X_CM_initial by point-to-point ICP of the model onto the cluster. Errors: empty clouds.
Expected<IcpResult> RefineIcp(const OrientedCloud& model, const OrientedCloud& cluster,
                              const Eigen::Matrix4f& X_CM_initial, const IcpConfig& config);

/// How well a model placed at X_CM explains a cluster seen from `viewpoint` (both in one frame):
/// the share of the model points the viewpoint expects to see that have a cluster point within `radius`
/// (visible fitness) and the share of cluster points with a model point within `radius` (coverage).
struct AlignmentScore {
  double visible_fitness = 0, coverage = 0;
  double score() const { return visible_fitness * coverage; }
};
AlignmentScore ScoreAlignment(const OrientedCloud& model, const OrientedCloud& cluster, const Eigen::Matrix4f& X_CM,
                              const Viewpoint& viewpoint, double radius);

}  // namespace restock
