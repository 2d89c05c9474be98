// PCL translation unit for the two state-of-the-art baselines (global VFH, local SHOT).
#include "core/perception/baselines.h"
#include "core/common/wall_clock.h"

#include <pcl/correspondence.h>
#include <pcl/features/shot_omp.h>
#include <pcl/features/vfh.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/recognition/cg/geometric_consistency.h>
// Compiled here from PCL's template rather than linked: libpcl_recognition maps so much address
// space that a job under `batch run --memory-limit-mb 512` could not even load.
#include <pcl/recognition/impl/cg/geometric_consistency.hpp>
#include <pcl/search/kdtree.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>
#include <unordered_map>

#include "core/perception/icp.h"

namespace restock {
namespace {

using Clock = WallClock;
using Cloud = pcl::PointCloud<pcl::PointNormal>;

Cloud::Ptr ToPcl(const OrientedCloud& c) {
  auto out = pcl::make_shared<Cloud>();
  out->resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    (*out)[i].getVector3fMap() = c.points[i];
    (*out)[i].getNormalVector3fMap() = c.normals[i];
  }
  return out;
}

Eigen::Vector3f Centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& p : points) c += p / static_cast<float>(points.size());
  return c;
}

// PCL's VFH of a cloud with normals seen from `viewpoint` (308 bins, normalised).
std::vector<float> Vfh(const OrientedCloud& cloud, const Eigen::Vector3f& viewpoint) {
  const auto pc = ToPcl(cloud);
  pcl::VFHEstimation<pcl::PointNormal, pcl::PointNormal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud(pc);
  vfh.setInputNormals(pc);
  vfh.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
  vfh.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  pcl::PointCloud<pcl::VFHSignature308> out;
  vfh.compute(out);
  if (out.empty()) return {};
  return std::vector<float>(out[0].histogram, out[0].histogram + 308);
}

// Chi-square distance of two histograms, the usual metric for VFH (PCL's cluster recognition).
double ChiSquare(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] + b[i] > 0) d += (a[i] - b[i]) * (a[i] - b[i]) / (a[i] + b[i]);
  return d;
}

// The key of the grid cell across the line of sight (axes a, b) that holds `p`. Shifted as
// unsigned: a left shift of a negative signed value is undefined (UBSan found it).
int64_t CellKey(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b, double cell) {
  const auto u = static_cast<uint64_t>(static_cast<int64_t>(std::floor(p.dot(a) / cell)));
  const auto v = static_cast<uint64_t>(static_cast<int64_t>(std::floor(p.dot(b) / cell)));
  return static_cast<int64_t>((u << 32) ^ (v & 0xffffffffu));
}

// The model points a camera far along `direction` sees: facing it, and nearest in their cell of
// a grid across the line of sight.
OrientedCloud ViewOf(const OrientedCloud& model, const Eigen::Vector3f& direction, double cell) {
  const Eigen::Vector3f a = direction.unitOrthogonal(), b = direction.cross(a);
  std::unordered_map<int64_t, size_t> nearest;
  for (size_t i = 0; i < model.size(); ++i) {
    if (model.normals[i].dot(direction) < 0.3f) continue;  // as SeenFrom: within 72.5 deg of head-on
    auto [it, fresh] = nearest.emplace(CellKey(model.points[i], a, b, cell), i);
    if (!fresh && model.points[i].dot(direction) > model.points[it->second].dot(direction)) it->second = i;
  }
  OrientedCloud view;
  for (size_t i = 0; i < model.size(); ++i) {
    const auto it = nearest.find(CellKey(model.points[i], a, b, cell));
    if (it == nearest.end() || it->second != i) continue;
    view.points.push_back(model.points[i]);
    view.normals.push_back(model.normals[i]);
  }
  return view;
}

// Uniformly sampled keypoints of a cloud and their SHOT descriptors over the whole cloud; those
// PCL could not describe (NaN) are dropped.
LocalLibrary::Model Describe(const OrientedCloud& cloud, const LocalConfig& c) {
  const auto surface = ToPcl(cloud);
  pcl::UniformSampling<pcl::PointNormal> sampling;
  sampling.setInputCloud(surface);
  sampling.setRadiusSearch(c.keypoint_radius_m);
  auto keypoints = pcl::make_shared<Cloud>();
  sampling.filter(*keypoints);
  pcl::SHOTEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::SHOT352> shot;
  shot.setInputCloud(keypoints);
  shot.setInputNormals(surface);
  shot.setSearchSurface(surface);
  shot.setRadiusSearch(c.shot_radius_m);
  shot.setNumberOfThreads(1);  // one thread: the descriptors cannot depend on the thread count
  pcl::PointCloud<pcl::SHOT352> descriptors;
  shot.compute(descriptors);
  LocalLibrary::Model m;
  for (size_t i = 0; i < keypoints->size() && i < descriptors.size(); ++i) {
    if (!std::isfinite(descriptors[i].descriptor[0])) continue;
    m.keypoints.points.push_back((*keypoints)[i].getVector3fMap());
    m.keypoints.normals.push_back((*keypoints)[i].getNormalVector3fMap());
    m.shot.emplace_back(descriptors[i].descriptor, descriptors[i].descriptor + 352);
  }
  return m;
}

// The best of several starting poses on a cluster after a short ICP each, by the verification
// score (in parallel; each independent, so the thread count does not change the answer).
ClusterAlignment BestRefined(const DescribedCloud& model, const DescribedCloud& cluster,
                             const std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>>& starts,
                             const Viewpoint& view, const PipelineConfig& config) {
  std::vector<std::optional<ClusterAlignment>> refined(starts.size());
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < static_cast<int>(starts.size()); ++k)
    refined[k] = RefineAndScore(model, cluster, ClusterAlignment{}, starts[k], view, config);
  ClusterAlignment best;
  best.score = -1;
  for (const auto& a : refined)
    if (a && a->score > best.score) best = *a;
  if (best.score < 0) best.X_CM = starts.empty() ? Eigen::Matrix4f::Identity() : starts.front();
  return best;
}

// The common end of both baselines: the chosen cluster's pose refined by ICP, the recognition
// filled in, its times too.
Expected<Recognition> Finish(Recognition r, const SceneSegmentation& scene, const DescribedCloud& model,
                             const Eigen::Matrix4f& X0, const Pose& X_BC, const PipelineConfig& config) {
  const auto t0 = Clock::now();
  auto refined = RefineIcp(VisibleSide(model.cloud, X0, scene.view), scene.described[r.cluster].cloud, X0, config.icp);
  if (!refined.ok()) return refined.error();
  r.times.icp = SecondsSince(t0);
  r.X_BO_coarse = X0;
  r.X_BO = refined.value().X_CM;
  r.icp_iterations = refined.value().iterations;
  r.X_CO = X_BC.inverse().matrix().cast<float>() * r.X_BO;
  r.cluster_points = scene.clusters[r.cluster].size();
  const AlignmentScore s = ScoreAlignment(model.cloud, scene.described[r.cluster].cloud, r.X_BO, scene.view,
                                          config.verify.radius_m);
  r.fitness = s.visible_fitness;
  return r;
}

}  // namespace

Expected<VfhLibrary> VfhLibrary::Build(const ModelLibrary& models, const VfhConfig& c) {
  if (c.views < 4 || !(c.view_cell_m > 0) || c.rolls < 1)
    return MakeError(ErrorCode::kInvalidArgument, "VFH: views (" + std::to_string(c.views) + ") must be >= 4, rolls (" +
                                                      std::to_string(c.rolls) + ") >= 1 and view_cell_m > 0");
  VfhLibrary lib;
  lib.config_ = c;
  for (const auto& label : models.Labels()) {
    const OrientedCloud& model = models.Find(label)->cloud;
    for (int k = 0; k < c.views; ++k) {
      // Fibonacci sphere: directions spread evenly over the sphere.
      const double z = 1 - 2 * (k + 0.5) / c.views, r = std::sqrt(1 - z * z), phi = k * M_PI * (3 - std::sqrt(5.0));
      const Eigen::Vector3f d(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                              static_cast<float>(z));
      const OrientedCloud view = ViewOf(model, d, c.view_cell_m);
      if (view.size() < 30) continue;
      const Eigen::Vector3f centroid = Centroid(view.points);
      auto vfh = Vfh(view, centroid + static_cast<float>(c.view_distance_m) * d);
      if (!vfh.empty()) lib.views_.push_back({label, d, centroid, std::move(vfh)});
    }
  }
  if (lib.views_.empty()) return MakeError(ErrorCode::kInvalidArgument, "VFH: no model gave a describable view");
  return lib;
}

Expected<LocalLibrary> LocalLibrary::Build(const ModelLibrary& models, const LocalConfig& c) {
  if (!(c.keypoint_radius_m > 0) || !(c.shot_radius_m > 0) || !(c.cg_size_m > 0) || c.cg_threshold < 3)
    return MakeError(ErrorCode::kInvalidArgument, "local pipeline: radii must be > 0 and cg_threshold >= 3");
  LocalLibrary lib;
  lib.config_ = c;
  for (const auto& label : models.Labels()) {
    LocalLibrary::Model m = Describe(models.Find(label)->cloud, c);
    if (m.shot.size() < 3)
      return MakeError(ErrorCode::kInvalidArgument, "local pipeline: model '" + label + "' has " +
                                                        std::to_string(m.shot.size()) + " describable keypoints");
    lib.models_[label] = std::move(m);
  }
  return lib;
}

const LocalLibrary::Model* LocalLibrary::Find(const std::string& label) const {
  const auto it = models_.find(label);
  return it == models_.end() ? nullptr : &it->second;
}

Expected<Recognition> RecognizeVfh(const SceneSegmentation& scene, const ModelLibrary& models, const VfhLibrary& views,
                                   const std::string& target, const Pose& X_BC, const PipelineConfig& config) {
  const DescribedCloud* model = models.Find(target);
  if (!model) return MakeError(ErrorCode::kNotFound, "VFH: target '" + target + "' is not among the PC-models");
  Recognition r;
  r.target = target;
  const auto t0 = Clock::now();
  const Eigen::Vector3f camera = X_BC.translation().cast<float>();
  // Each cluster is classified by its nearest view over every model; the target's clusters are
  // those whose nearest view is one of its own, the nearest of them wins.
  r.per_cluster.resize(scene.described.size());
  double best = std::numeric_limits<double>::infinity();
  std::vector<float> chosen_vfh;
  for (size_t j = 0; j < scene.described.size(); ++j) {
    const OrientedCloud& cluster = scene.described[j].cloud;
    if (cluster.size() < 30) continue;
    auto vfh = Vfh(cluster, camera);
    if (vfh.empty()) continue;
    const VfhLibrary::View* nearest = nullptr;
    double d_all = std::numeric_limits<double>::infinity(), d_own = d_all;
    for (const auto& v : views.views()) {
      const double d = ChiSquare(vfh, v.vfh);
      if (d < d_all) d_all = d, nearest = &v;
      if (v.label == target) d_own = std::min(d_own, d);
    }
    r.per_cluster[j].score = std::isfinite(d_own) ? 1 / (1 + d_own) : 0;  // the target's similarity, for the tables
    if (nearest && nearest->label == target && d_all < best) {
      best = d_all;
      r.cluster = static_cast<int>(j);
      chosen_vfh = std::move(vfh);
    }
  }
  r.times.opransac = SecondsSince(t0);  // the matching stage's time, in the slot the tables read
  if (r.cluster < 0) return r;
  r.recognized = true;
  r.score = 1 / (1 + best);
  // The target's nearest views give candidate poses: each view's direction onto the line of
  // sight, its centroid onto the cluster's, turned about the line of sight; a short ICP and the
  // verification score choose among them.
  const auto t1 = Clock::now();
  std::vector<std::pair<double, const VfhLibrary::View*>> own;
  for (const auto& v : views.views())
    if (v.label == target) own.emplace_back(ChiSquare(chosen_vfh, v.vfh), &v);
  std::sort(own.begin(), own.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (static_cast<int>(own.size()) > views.config().candidate_views) own.resize(views.config().candidate_views);
  const DescribedCloud& cluster = scene.described[r.cluster];
  const Eigen::Vector3f c = Centroid(cluster.cloud.points), sight = (camera - c).normalized();
  std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> starts;
  for (const auto& [distance, view] : own) {
    const Eigen::Matrix3f R0 = Eigen::Quaternionf::FromTwoVectors(view->direction, sight).toRotationMatrix();
    for (int k = 0; k < views.config().rolls; ++k) {
      Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
      X.linear() = Eigen::AngleAxisf(static_cast<float>(2 * M_PI * k / views.config().rolls), sight) * R0;
      X.translation() = c - X.linear() * view->centroid;
      starts.push_back(X.matrix());
    }
  }
  const ClusterAlignment best_pose = BestRefined(*model, cluster, starts, scene.view, config);
  r.times.verify = SecondsSince(t1);
  return Finish(std::move(r), scene, *model, best_pose.X_CM, X_BC, config);
}

Expected<Recognition> RecognizeLocal(const SceneSegmentation& scene, const ModelLibrary& models,
                                     const LocalLibrary& library, const std::string& target, const Pose& X_BC,
                                     const PipelineConfig& config) {
  const DescribedCloud* model = models.Find(target);
  const LocalLibrary::Model* described = library.Find(target);
  if (!model || !described) return MakeError(ErrorCode::kNotFound, "local pipeline: target '" + target + "' is not among the PC-models");
  const LocalConfig& c = library.config();
  Recognition r;
  r.target = target;
  const auto t0 = Clock::now();
  // The model's descriptors in a k-d tree; each cluster keypoint's nearest is a correspondence
  // when close enough (PCL's correspondence-grouping tutorial).
  auto model_shot = pcl::make_shared<pcl::PointCloud<pcl::SHOT352>>();
  model_shot->resize(described->shot.size());
  for (size_t i = 0; i < described->shot.size(); ++i)
    std::copy(described->shot[i].begin(), described->shot[i].end(), (*model_shot)[i].descriptor);
  pcl::KdTreeFLANN<pcl::SHOT352> tree;
  tree.setInputCloud(model_shot);
  auto model_keys = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : described->keypoints.points) model_keys->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  r.per_cluster.resize(scene.described.size());
  size_t best = 0;
  std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> starts;
  for (size_t j = 0; j < scene.described.size(); ++j) {
    if (scene.described[j].cloud.size() < 30) continue;
    const LocalLibrary::Model scene_part = Describe(scene.described[j].cloud, c);
    auto correspondences = pcl::make_shared<pcl::Correspondences>();
    std::vector<int> index(1);
    std::vector<float> d2(1);
    for (size_t i = 0; i < scene_part.shot.size(); ++i) {
      pcl::SHOT352 q;
      std::copy(scene_part.shot[i].begin(), scene_part.shot[i].end(), q.descriptor);
      if (tree.nearestKSearch(q, 1, index, d2) == 1 && d2[0] < c.max_descriptor_sq)
        correspondences->emplace_back(index[0], static_cast<int>(i), d2[0]);
    }
    if (correspondences->size() < static_cast<size_t>(c.cg_threshold)) continue;
    auto scene_keys = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : scene_part.keypoints.points) scene_keys->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    pcl::GeometricConsistencyGrouping<pcl::PointXYZ, pcl::PointXYZ> grouping;
    grouping.setGCSize(c.cg_size_m);
    grouping.setGCThreshold(c.cg_threshold);
    grouping.setInputCloud(model_keys);
    grouping.setSceneCloud(scene_keys);
    grouping.setModelSceneCorrespondences(correspondences);
    std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> poses;
    std::vector<pcl::Correspondences> groups;
    grouping.recognize(poses, groups);
    size_t largest = 0;
    for (const auto& g : groups) largest = std::max(largest, g.size());
    r.per_cluster[j].score = static_cast<double>(largest);
    if (largest > best) {  // the cluster with the largest consistent group wins; all its poses compete
      best = largest;
      r.cluster = static_cast<int>(j);
      starts.assign(poses.begin(), poses.end());
    }
  }
  r.times.opransac = SecondsSince(t0);
  if (r.cluster < 0) return r;
  r.recognized = true;
  r.score = static_cast<double>(best);
  const auto t1 = Clock::now();
  const ClusterAlignment best_pose = BestRefined(*model, scene.described[r.cluster], starts, scene.view, config);
  r.times.verify = SecondsSince(t1);
  return Finish(std::move(r), scene, *model, best_pose.X_CM, X_BC, config);
}

}  // namespace restock
