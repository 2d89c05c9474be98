// PCL translation unit for the ICP refinement.
#include "core/perception/icp.h"

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <cmath>

#include "core/perception/grid_search.h"

namespace restock {
namespace {

// PCL keeps the iteration count protected; report it.
class CountingIcp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int Iterations() const { return nr_iterations_; }
};

}  // namespace

OrientedCloud VisibleSide(const OrientedCloud& model, const Eigen::Matrix4f& X_CM, const Viewpoint& view) {
  const Eigen::Isometry3f X(X_CM);
  OrientedCloud visible;
  for (size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3f p = X * model.points[i];
    if (view.Expects(p, X.linear() * model.normals[i])) {
      visible.points.push_back(model.points[i]);
      visible.normals.push_back(model.normals[i]);
    }
  }
  return visible.size() >= 3 ? visible : model;
}

Expected<IcpResult> RefineIcp(const OrientedCloud& model, const OrientedCloud& cluster,
                              const Eigen::Matrix4f& X_CM_initial, const IcpConfig& c) {
  if (model.size() < 3 || cluster.size() < 3)
    return MakeError(ErrorCode::kInvalidArgument, "ICP: model (" + std::to_string(model.size()) + ") or cluster (" +
                                                      std::to_string(cluster.size()) + ") has fewer than 3 points");
  auto source = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  source->resize(model.size());
  target->resize(cluster.size());
  for (size_t i = 0; i < model.size(); ++i) (*source)[i].getVector3fMap() = model.points[i];
  for (size_t i = 0; i < cluster.size(); ++i) (*target)[i].getVector3fMap() = cluster.points[i];
  CountingIcp icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setSearchMethodTarget(MakeGridSearch<pcl::PointXYZ>(static_cast<float>(c.max_correspondence_m)));
  icp.setMaxCorrespondenceDistance(c.max_correspondence_m);
  icp.setRANSACOutlierRejectionThreshold(c.outlier_threshold_m);
  icp.setMaximumIterations(c.max_iterations);
  icp.setTransformationEpsilon(c.transformation_epsilon);
  icp.setEuclideanFitnessEpsilon(c.fitness_epsilon_m2);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, X_CM_initial);
  IcpResult r;
  r.converged = icp.hasConverged();
  r.iterations = icp.Iterations();
  r.X_CM = r.converged ? icp.getFinalTransformation() : X_CM_initial;
  r.rms_m = std::sqrt(icp.getFitnessScore(c.max_correspondence_m));
  return r;
}

AlignmentScore ScoreAlignment(const OrientedCloud& model, const OrientedCloud& cluster, const Eigen::Matrix4f& X_CM,
                              const Viewpoint& viewpoint, double radius) {
  AlignmentScore s;
  if (model.size() == 0 || cluster.size() == 0) return s;
  auto cloud = [](const std::vector<Eigen::Vector3f>& pts, const Eigen::Isometry3f& X) {
    auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    out->resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) (*out)[i].getVector3fMap() = X * pts[i];
    return out;
  };
  const Eigen::Isometry3f X(X_CM);
  const auto placed = cloud(model.points, X);
  const auto target = cloud(cluster.points, Eigen::Isometry3f::Identity());
  const float r = static_cast<float>(radius);
  GridSearch<pcl::PointXYZ> model_grid(r), cluster_grid(r);
  model_grid.setInputCloud(placed);
  cluster_grid.setInputCloud(target);
  int idx = 0;
  float d2 = 0;
  size_t facing = 0, expected = 0, hits = 0, covered = 0;
  for (size_t i = 0; i < placed->size(); ++i) {
    const Eigen::Vector3f p = (*placed)[i].getVector3fMap();
    const auto seen = i < model.normals.size() ? viewpoint.Classify(p, X.linear() * model.normals[i])
                                               : Viewpoint::Seen::kExpected;
    facing += seen != Viewpoint::Seen::kBackFacing;
    if (seen != Viewpoint::Seen::kExpected) continue;
    ++expected;
    hits += cluster_grid.Nearest(p, r, idx, d2);
  }
  for (const auto& q : *target) covered += model_grid.Nearest(q.getVector3fMap(), r, idx, d2);
  s.visible_fitness = VisibleFitness(hits, expected, facing);
  s.coverage = static_cast<double>(covered) / target->size();
  return s;
}

}  // namespace restock
