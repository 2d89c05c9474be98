// The hybrid pipeline end to end (paper, section 2.3.3): a depth frame and the camera's estimated
// extrinsics in, the target product's cluster, fitness and 6D pose out. No ground truth involved.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/perception/opransac.h"
#include "core/perception/pipeline_config.h"
#include "core/perception/segmentation.h"

namespace restock {

/// PC-models by label, each prepared once (MLS, VoxelGrid, FPFH) for the given configuration.
class ModelLibrary {
 public:
  /// Adds a model; errors name the label and why preparation failed.
  Status Add(const std::string& label, const OrientedCloud& pc_model, const PipelineConfig& config);
  const DescribedCloud* Find(const std::string& label) const;
  std::vector<std::string> Labels() const;

 private:
  std::map<std::string, DescribedCloud> models_;
};

/// Every product of a catalog, its PC-model read from the catalog's file and prepared. Errors
/// name the file or the label.
Expected<ModelLibrary> LibraryFromCatalog(const ProductCatalog& catalog, const PipelineConfig& config);

/// Wall time of each stage [s].
struct StageTimes {
  double pass_through = 0, plane = 0, clusters = 0, describe_clusters = 0, opransac = 0, verify = 0, icp = 0,
         total = 0;
};

/// Verified scores of models on a scene's clusters, kept with the scene so that recognizing several
/// targets in it verifies each (method, cluster, model) once: the identity check of every target
/// asks for every other model on its chosen cluster. Assumes one configuration per scene.
/// Thread-safe.
class VerificationCache {
 public:
  std::optional<double> Find(const std::string& method, int cluster, const std::string& label) const;
  void Put(const std::string& method, int cluster, const std::string& label, double score);

 private:
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, int, std::string>, double> scores_;
};

/// Everything the pipeline found in one scene, kept for pictures and scoring.
struct SceneSegmentation {
  Points after_pass_through;          // base frame (camera frame without extrinsics)
  Eigen::Vector4f plane{0, 0, 1, 0};
  Points above_plane;
  std::vector<Points> clusters;        // largest first
  std::vector<DescribedCloud> described;  // (clusters.size()) after MLS, VoxelGrid, FPFH
  Viewpoint view;  // the camera centre; from a depth frame, the frame too (what could be seen)
  std::shared_ptr<VerificationCache> verified = std::make_shared<VerificationCache>();
};

/// The answer for one target product.
struct Recognition {
  std::string target;
  bool recognized = false;
  double fitness = 0;  // equation 2
  double score = 0;    // what chose the cluster (the fitness for "paper")
  int cluster = -1;
  size_t cluster_points = 0;
  Eigen::Matrix4f X_BO_coarse = Eigen::Matrix4f::Identity();  // OPRANSAC, base frame
  Eigen::Matrix4f X_BO = Eigen::Matrix4f::Identity();         // after ICP, base frame
  Eigen::Matrix4f X_CO = Eigen::Matrix4f::Identity();         // after ICP, camera frame
  std::vector<ClusterAlignment> per_cluster;                  // this target's fitness-matrix row
  // When the identity check rejected the chosen cluster: the model that explains it better.
  std::string rival;
  double rival_score = 0;
  int icp_iterations = 0;
  StageTimes times;
};

/// Stages 1-6 on a depth frame: PassThrough, plane, clusters, and their description. X_BC is the
/// estimated camera pose in the base frame (identity when unknown: then the camera frame is the
/// base frame and `up` points towards the camera).
Expected<SceneSegmentation> SegmentScene(const DepthImage& depth, const Pose& X_BC, const PipelineConfig& config,
                                         StageTimes* times = nullptr);

/// The same on a point cloud already in the base frame, seen from `camera_position_B`.
Expected<SceneSegmentation> SegmentCloud(const PointCloud& cloud_B, const Eigen::Vector3f& camera_position_B,
                                         const Eigen::Vector3f& up_B, const PipelineConfig& config,
                                         StageTimes* times = nullptr);

/// Ours: a short ICP (verify.icp_iterations) of the visible side from X0 onto the cluster, then
/// `c` rescored at the verify radius (visible fitness x coverage); none when ICP fails.
std::optional<ClusterAlignment> RefineAndScore(const DescribedCloud& model, const DescribedCloud& cluster,
                                               ClusterAlignment c, const Eigen::Matrix4f& X0, const Viewpoint& view,
                                               const PipelineConfig& config);

/// Stages 7-8 for one target: OPRANSAC over the scene's clusters, ICP on the chosen one.
Expected<Recognition> RecognizeTarget(const SceneSegmentation& scene, const ModelLibrary& models,
                                      const std::string& target, const Pose& X_BC, const Opransac& opransac,
                                      const PipelineConfig& config);

}  // namespace restock
