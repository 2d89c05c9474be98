// PCL translation unit for the description stages.
#include "core/perception/features.h"

#include <pcl/features/fpfh_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/surface/mls.h>

#include "core/perception/grid_search.h"

namespace restock {

Expected<OrientedCloud> SmoothMls(const OrientedCloud& input, const MlsConfig& c,
                                  const std::optional<Eigen::Vector3f>& viewpoint) {
  if (input.size() < 10)
    return MakeError(ErrorCode::kInvalidArgument, "MLS: " + std::to_string(input.size()) +
                                                      " points are too few to smooth");
  const bool has_normals = input.normals.size() == input.points.size();
  if (!has_normals && !viewpoint)
    return MakeError(ErrorCode::kInvalidArgument, "MLS: a cloud without normals needs a viewpoint to orient them");
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(input.size());
  for (size_t i = 0; i < input.size(); ++i) (*cloud)[i].getVector3fMap() = input.points[i];
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(cloud);
  mls.setSearchMethod(MakeGridSearch<pcl::PointXYZ>(static_cast<float>(c.search_radius_m)));
  mls.setSearchRadius(c.search_radius_m);
  mls.setPolynomialOrder(c.polynomial_order);
  mls.setComputeNormals(true);
  pcl::PointCloud<pcl::PointNormal> out;
  mls.process(out);
  const auto corr = mls.getCorrespondingIndices();
  OrientedCloud result;
  for (size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3f p = out[i].getVector3fMap();
    Eigen::Vector3f n = out[i].getNormalVector3fMap();
    if (!p.allFinite() || !n.allFinite() || n.norm() < 0.5f) continue;
    // Orient: agree with the input's own normal, or face the viewpoint.
    const Eigen::Vector3f ref = has_normals && corr && i < corr->indices.size()
                                    ? input.normals[corr->indices[i]]
                                    : Eigen::Vector3f(*viewpoint - p);
    if (n.dot(ref) < 0) n = -n;
    result.points.push_back(p);
    result.normals.push_back(n.normalized());
  }
  if (result.size() < 10)
    return MakeError(ErrorCode::kInvalidArgument, "MLS: only " + std::to_string(result.size()) +
                                                      " points survived smoothing (search radius " +
                                                      std::to_string(c.search_radius_m) + " m too small?)");
  return result;
}

OrientedCloud Downsample(const OrientedCloud& input, const VoxelConfig& c) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  cloud->resize(input.size());
  const bool has_normals = input.normals.size() == input.points.size();
  for (size_t i = 0; i < input.size(); ++i) {
    (*cloud)[i].getVector3fMap() = input.points[i];
    (*cloud)[i].getNormalVector3fMap() = has_normals ? input.normals[i] : Eigen::Vector3f::Zero();
  }
  pcl::VoxelGrid<pcl::PointNormal> grid;
  grid.setInputCloud(cloud);
  const float leaf = static_cast<float>(c.leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setDownsampleAllData(true);  // average the normals too
  pcl::PointCloud<pcl::PointNormal> out;
  grid.filter(out);
  OrientedCloud result;
  for (const auto& p : out) {
    result.points.push_back(p.getVector3fMap());
    if (has_normals) {
      const Eigen::Vector3f n = p.getNormalVector3fMap();
      result.normals.push_back(n.norm() > 1e-6f ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ());
    }
  }
  return result;
}

Expected<DescribedCloud> DescribeFpfh(const OrientedCloud& input, const FpfhConfig& c) {
  if (input.size() < 5)
    return MakeError(ErrorCode::kInvalidArgument, "FPFH: " + std::to_string(input.size()) + " points are too few");
  if (input.normals.size() != input.points.size())
    return MakeError(ErrorCode::kInvalidArgument, "FPFH: the cloud has no normals");
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  cloud->resize(input.size());
  for (size_t i = 0; i < input.size(); ++i) {
    (*cloud)[i].getVector3fMap() = input.points[i];
    (*cloud)[i].getNormalVector3fMap() = input.normals[i];
  }
  pcl::FPFHEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(cloud);
  fpfh.setSearchMethod(MakeGridSearch<pcl::PointNormal>(static_cast<float>(c.feature_radius_m / 2)));
  fpfh.setRadiusSearch(c.feature_radius_m);
  pcl::PointCloud<pcl::FPFHSignature33> features;
  fpfh.compute(features);
  DescribedCloud out;
  out.cloud = input;
  out.features.resize(features.size());
  for (size_t i = 0; i < features.size(); ++i)
    std::copy(features[i].histogram, features[i].histogram + 33, out.features[i].begin());
  return out;
}

Expected<DescribedCloud> PrepareForMatching(const OrientedCloud& input, const PipelineConfig& config,
                                            const std::optional<Eigen::Vector3f>& viewpoint) {
  auto smooth = SmoothMls(input, config.mls, viewpoint);
  if (!smooth.ok()) return smooth.error();
  const OrientedCloud sparse = Downsample(smooth.value(), config.voxel);
  return DescribeFpfh(sparse, config.fpfh);
}

}  // namespace restock
