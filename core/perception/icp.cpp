// PCL translation unit for the ICP refinement.
#include "core/perception/icp.h"

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <cmath>

namespace restock {
namespace {

// PCL keeps the iteration count protected; report it.
class CountingIcp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int Iterations() const { return nr_iterations_; }
};

}  // namespace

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

}  // namespace restock
