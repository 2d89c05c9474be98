// PCL translation unit for the segmentation stages.
#include "core/perception/segmentation.h"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "core/perception/grid_search.h"

namespace restock {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const Points& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*cloud)[i].getVector3fMap() = points[i];
  return cloud;
}

}  // namespace

Expected<Points> PassThrough(const PointCloud& cloud, const PassThroughConfig& c) {
  Points out;
  size_t finite = 0;
  const Eigen::Vector3f lo = c.min.cast<float>(), hi = c.max.cast<float>();
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    ++finite;
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) out.push_back(p);
  }
  if (finite == 0)
    return MakeError(ErrorCode::kInvalidArgument, "PassThrough: the input cloud has no finite point (" +
                                                      std::to_string(cloud.points.size()) + " points, all NaN)");
  if (!out.empty() && c.prefilter_leaf_m > 0) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(ToPcl(out));
    const float leaf = static_cast<float>(c.prefilter_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<pcl::PointXYZ> thin;
    grid.filter(thin);
    out.clear();
    for (const auto& p : thin) out.push_back(p.getVector3fMap());
  }
  if (out.empty()) {
    std::ostringstream m;
    m << "PassThrough: none of the " << finite << " finite points lies inside the box [" << c.min.transpose()
      << "] .. [" << c.max.transpose() << "] (is the cloud in the frame the box is given in?)";
    return MakeError(ErrorCode::kInvalidArgument, m.str());
  }
  return out;
}

Expected<PlaneSegmentation> SegmentPlane(const Points& points, const PlaneConfig& c,
                                         const Eigen::Vector3f& up, uint64_t seed) {
  if (points.size() < static_cast<size_t>(std::max(3, c.normal_k)))
    return MakeError(ErrorCode::kInvalidArgument, "plane segmentation: " + std::to_string(points.size()) +
                                                      " points are too few for normals from k = " +
                                                      std::to_string(c.normal_k) + " neighbours");
  auto cloud = ToPcl(points);
  // The plane is fitted on a coarser grid (the support is large and flat); all points are
  // classified against it below.
  if (c.fit_leaf_m > 0) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const float leaf = static_cast<float>(c.fit_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    auto thin = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    grid.filter(*thin);
    if (thin->size() >= static_cast<size_t>(std::max(3, c.normal_k))) cloud = thin;
  }
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  // Cells about the radius that holds k neighbours at this density.
  ne.setSearchMethod(MakeGridSearch<pcl::PointXYZ>(static_cast<float>(std::max(0.008, 2 * c.fit_leaf_m))));
  ne.setKSearch(c.normal_k);
  ne.compute(*normals);

  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_NORMAL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setNormalDistanceWeight(c.normal_distance_weight);
  seg.setMaxIterations(c.max_iterations);
  seg.setDistanceThreshold(c.distance_threshold_m);
  seg.setInputCloud(cloud);
  seg.setInputNormals(normals);
  // PCL's sample consensus draws from the C library's rand(): seed it for a repeatable fit.
  std::srand(static_cast<unsigned>(seed));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeffs;
  seg.segment(inliers, coeffs);
  if (inliers.indices.size() < 3 || coeffs.values.size() != 4)
    return MakeError(ErrorCode::kNotFound, "plane segmentation: no plane found among " +
                                               std::to_string(points.size()) + " points (distance threshold " +
                                               std::to_string(c.distance_threshold_m) + " m)");
  PlaneSegmentation out;
  out.coefficients = Eigen::Vector4f(coeffs.values[0], coeffs.values[1], coeffs.values[2], coeffs.values[3]);
  out.coefficients /= out.coefficients.head<3>().norm();
  if (out.coefficients.head<3>().dot(up) < 0) out.coefficients = -out.coefficients;
  out.inlier_count = inliers.indices.size();
  for (const auto& p : points)
    if (out.coefficients.head<3>().dot(p) + out.coefficients.w() > c.above_plane_m) out.above.push_back(p);
  return out;
}

Expected<std::vector<Points>> ExtractClusters(const Points& points, const ClusterConfig& c) {
  if (points.empty())
    return MakeError(ErrorCode::kNotFound, "clustering: nothing stands on the support plane");
  const auto cloud = ToPcl(points);
  auto tree = MakeGridSearch<pcl::PointXYZ>(static_cast<float>(c.tolerance_m));
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
  ece.setClusterTolerance(c.tolerance_m);
  ece.setMinClusterSize(c.min_points);
  ece.setMaxClusterSize(c.max_points);
  ece.setSearchMethod(tree);
  ece.setInputCloud(cloud);
  ece.extract(found);
  if (found.empty())
    return MakeError(ErrorCode::kNotFound, "clustering: no cluster of at least " + std::to_string(c.min_points) +
                                               " points within d_t = " + std::to_string(c.tolerance_m) +
                                               " m among " + std::to_string(points.size()) + " points");
  std::vector<Points> clusters;
  for (const auto& idx : found) {
    Points cl;
    cl.reserve(idx.indices.size());
    for (int i : idx.indices) cl.push_back(points[i]);
    clusters.push_back(std::move(cl));
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const Points& a, const Points& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace restock
