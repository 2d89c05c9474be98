#include "core/viz/recognition_pictures.h"

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/viz/cloud_view.h"

namespace restock {
namespace {

std::vector<Eigen::Vector3f> Moved(const std::vector<Eigen::Vector3f>& pts, const Eigen::Matrix4f& X) {
  const Eigen::Isometry3f T(X);
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : pts) out.push_back(T * p);
  return out;
}

void Save(const Image& img, const std::filesystem::path& path) {
  const Status s = WritePng(img, path.string());
  if (!s.ok()) throw RestockError(s.error());
}

// Figure 11: the scene, then what each segmentation stage keeps.
void WriteSegmentationStages(const std::filesystem::path& out, const PointCloud& scene_B, const SceneSegmentation& seg,
                             const Eigen::Vector3d& camera_B) {
  const Eigen::Vector3d centre = Centroid(seg.after_pass_through);
  // Look from above and behind the camera, so the view resembles the camera's but shows depth.
  const Eigen::Vector3d eye = centre + 1.3 * (camera_B - centre) + Eigen::Vector3d(0, 0, 0.35);
  std::vector<Eigen::Vector3f> scene_points;
  for (const auto& p : scene_B.points)
    if (p.allFinite() && (p.cast<double>() - centre).norm() < 1.5) scene_points.push_back(p);
  Save(ViewClouds({{scene_points, {90, 90, 90}}}, eye, centre, "1. scene (base frame)"), out / "stage1_scene.png");
  Save(ViewClouds({{seg.after_pass_through, {60, 60, 160}}}, eye, centre, "2. after PassThrough"),
       out / "stage2_pass_through.png");
  Save(ViewClouds({{seg.above_plane, {60, 140, 60}}}, eye, centre, "3. support plane removed"),
       out / "stage3_plane_removed.png");
  std::vector<CloudLayer> clusters;
  for (size_t j = 0; j < seg.clusters.size(); ++j) clusters.push_back({seg.clusters[j], LabelColour(static_cast<int>(j) + 1)});
  Save(ViewClouds(clusters, eye, centre, "4. clusters (" + std::to_string(seg.clusters.size()) + ")"),
       out / "stage4_clusters.png");
}

// Figure 12: the PC-model as sampled, and after MLS and VoxelGrid.
void WriteModel(const std::filesystem::path& out, const OrientedCloud& raw_model, const DescribedCloud& model,
                const std::string& label) {
  const Eigen::Vector3d mc = Centroid(raw_model.points);
  const Eigen::Vector3d model_eye = mc + Eigen::Vector3d(0.45, -0.35, 0.3);
  Save(ViewClouds({{raw_model.points, {40, 150, 40}}}, model_eye, mc, "PC-model " + label + " as sampled", 640, 480),
       out / "model_sampled.png");
  Save(ViewClouds({{model.cloud.points, {40, 150, 40}}}, model_eye, mc, "after MLS and VoxelGrid", 640, 480, 2),
       out / "model_prepared.png");
}

// Figure 8: cluster (green), OPRANSAC coarse (blue), ICP refined (yellow).
void WriteAlignments(const std::filesystem::path& out, const SceneSegmentation& seg, const DescribedCloud& model,
                     const Recognition& r, const Eigen::Vector3d& camera_B) {
  const auto& cl = seg.described[r.cluster].cloud.points;
  const Eigen::Vector3d cc = Centroid(cl);
  const Eigen::Vector3d e = cc + 0.55 * (camera_B - cc).normalized() + Eigen::Vector3d(0, 0, 0.12);
  Save(ViewClouds({{cl, {40, 170, 40}}, {Moved(model.cloud.points, r.X_BO_coarse), {40, 80, 220}}}, e, cc,
                  "OPRANSAC coarse (blue) on cluster (green)", 800, 600, 2),
       out / "alignment_opransac.png");
  Save(ViewClouds({{cl, {40, 170, 40}}, {Moved(model.cloud.points, r.X_BO), {230, 190, 20}}}, e, cc,
                  "ICP refined (yellow) on cluster (green)", 800, 600, 2),
       out / "alignment_icp.png");
}

}  // namespace

void WriteRecognitionPictures(const std::filesystem::path& out, const PointCloud& scene_B,
                              const SceneSegmentation& segmentation, const OrientedCloud& raw_model,
                              const DescribedCloud& model, const Recognition& recognition,
                              const Eigen::Vector3d& camera_B) {
  WriteSegmentationStages(out, scene_B, segmentation, camera_B);
  WriteModel(out, raw_model, model, recognition.target);
  if (recognition.cluster >= 0) WriteAlignments(out, segmentation, model, recognition, camera_B);
}

}  // namespace restock
