#include "bench/jobs/recognize_job.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "batch/result_json.h"
#include "core/io/model_files.h"
#include "core/io/pcd_io.h"
#include "core/perception/features.h"
#include "core/perception/recognizer.h"
#include "core/viz/recognition_pictures.h"
#include "sim/judge/scoring.h"
#include "sim/task/camera_calibration.h"
#include "sim/task/scene_capture.h"
#include "sim/task/scene_draw.h"

namespace restock {
namespace {

// The segmentation's stage times completed with the target's, and the total since t0.
StageTimes WithTargetTimes(StageTimes times, const Recognition& r, std::chrono::steady_clock::time_point t0) {
  times.opransac = r.times.opransac;
  times.verify = r.times.verify;
  times.icp = r.times.icp;
  times.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return times;
}

// The recognition judged against the simulator's ground truth, as `restock bench recognition` judges
// it: was the target on the tray, is the chosen cluster that product, is its pose good enough to grasp.
nlohmann::json JudgeRecognition(const World& world, const SceneSegmentation& seg, const Recognition& r,
                                const ProductSpec* spec) {
  const auto truths = TrueProductPoses(world);
  const auto specs = TrueProductSpecs(world);
  bool present = false;
  for (const auto& t : truths) present = present || (t.label == r.target && t.role != "shelf");
  const int instance = r.cluster >= 0 && r.cluster < static_cast<int>(seg.clusters.size())
                           ? ClusterInstance(seg.clusters[r.cluster], truths, specs) : -1;
  nlohmann::json j = {{"present", present}, {"cluster_is", instance >= 0 ? truths[instance].label : ""}};
  j["right_cluster"] = r.recognized && instance >= 0 && truths[instance].label == r.target;
  nlohmann::json clusters_are = nlohmann::json::array();  // which product each cluster is, per_cluster's order
  for (const auto& c : seg.clusters) {
    const int k = ClusterInstance(c, truths, specs);
    clusters_are.push_back(k >= 0 ? truths[k].label : "");
  }
  j["clusters_are"] = clusters_are;
  j["localized"] = false;
  if (j["right_cluster"].get<bool>() && spec) {
    Pose X = Pose::Identity();
    X.matrix() = r.X_BO.cast<double>();
    const PoseError e = ComputePoseError(*spec, truths[instance].X_BO, X);
    j["trans_mm"] = 1000 * e.trans_m;
    j["rot_deg"] = e.rot_deg;
    j["localized"] = Localized(*spec, e);
  }
  return j;
}

// Writes result.json (and prints it) for a finished recognition.
void WriteResult(const RecognizeJobOptions& opt, const Recognition& r, const SceneSegmentation& seg, const StageTimes& times,
                 const std::optional<SceneCalibration>& calibration = std::nullopt,
                 const nlohmann::json& judged = nullptr) {
  nlohmann::json j;
  if (!judged.is_null()) j["judged"] = judged;
  if (calibration)
    j["calibration"] = {{"trans_error_mm", calibration->trans_error_m * 1000},
                        {"rot_error_deg", calibration->rot_error_deg},
                        {"T_base_camera", RowMajorJson(calibration->X_BC.matrix())}};
  j["target"] = r.target;
  j["method"] = opt.method;
  j["recognized"] = r.recognized;
  if (!r.rival.empty()) j["rejected_for"] = {{"model", r.rival}, {"score", r.rival_score}};  // the identity check
  j["fitness"] = r.fitness;
  j["score"] = r.score;
  j["cluster"] = {{"index", r.cluster}, {"points", r.cluster_points}, {"count", seg.clusters.size()}};
  j["T_camera_object"] = RowMajorJson(r.X_CO);
  j["T_base_object"] = RowMajorJson(r.X_BO);
  j["time_s"] = {{"pass_through", times.pass_through}, {"plane", times.plane}, {"clusters", times.clusters},
                 {"describe_clusters", times.describe_clusters}, {"opransac", times.opransac},
                 {"verify", times.verify}, {"icp", times.icp}, {"total", times.total}};
  std::vector<double> row;
  nlohmann::json per_cluster = nlohmann::json::array();
  for (const auto& a : r.per_cluster) {
    row.push_back(a.fitness);
    per_cluster.push_back({{"fitness", a.fitness}, {"score", a.score}, {"visible_fitness", a.visible_fitness},
                           {"coverage", a.coverage}});
  }
  j["fitness_per_cluster"] = row;
  j["per_cluster"] = per_cluster;  // the model's row of the fitness matrix, with our score's terms
  j["icp_iterations"] = r.icp_iterations;
  std::filesystem::create_directories(opt.out);
  WriteResultJson(std::filesystem::path(opt.out) / "result.json", j);
  std::cout << j.dump(2) << "\n";
}

// A recorded cloud (any camera, metres) against PC-models or meshes: no simulator involved.
void RunRecorded(const RecognizeJobOptions& opt) {
  PipelineConfig config = opt.config.empty() ? PipelineConfig{} : LoadPipelineConfig(opt.config);
  if (opt.config.empty()) {
    // Without extrinsics the camera frame is the base frame: keep what lies 0.1-2.5 m ahead.
    config.pass_through.min = Eigen::Vector3d(-1.5, -1.5, 0.1);
    config.pass_through.max = Eigen::Vector3d(1.5, 1.5, 2.5);
  }
  if (opt.models.empty()) ThrowInvalid("--cloud needs --models (PCD files, meshes or folders of them)");
  auto method = MakeOpransac(opt.method);
  if (!method.ok()) throw RestockError(method.error());
  auto cloud = ReadPcd(opt.cloud);
  if (!cloud.ok()) throw RestockError(cloud.error());
  // Units: a cloud in millimetres has a median range in the hundreds.
  std::vector<float> ranges;
  for (const auto& p : cloud.value().points)
    if (p.allFinite()) ranges.push_back(p.norm());
  if (ranges.empty()) ThrowInvalid("cloud '" + opt.cloud + "' has no finite point");
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  const float median = ranges[ranges.size() / 2];
  if (median > 20)
    ThrowInvalid("cloud '" + opt.cloud + "': median range " + std::to_string(median) +
                 " looks like millimetres; the pipeline expects metres");
  auto models = LoadModels(opt.models);
  if (!models.ok()) throw RestockError(models.error());
  ModelLibrary library;
  OrientedCloud target_raw;
  for (const auto& m : models.value()) {
    if (m.normals_estimated) std::cerr << "restock: model '" << m.path << "' has no normals; estimated, facing outwards\n";
    const Status s = library.Add(m.label, m.cloud, config);
    if (!s.ok()) throw RestockError(s.error());
    if (m.label == opt.target) target_raw = m.cloud;
  }
  StageTimes times;
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  size_t n = 0;
  for (const auto& p : cloud.value().points)
    if (p.allFinite()) { centroid += p; ++n; }
  const Eigen::Vector3f up = -(centroid / static_cast<float>(n)).normalized();  // towards the camera
  // An organized capture is the depth image it came from: it is filtered, and the scores reason
  // about occlusion, as on a simulated frame.
  const std::optional<DepthImage> depth = Reproject(cloud.value());
  auto scene = depth ? SegmentScene(*depth, Pose::Identity(), config, &times)
                     : SegmentCloud(cloud.value(), Eigen::Vector3f::Zero(), up, config, &times);
  if (!scene.ok()) throw RestockError(scene.error());
  auto rec = RecognizeTarget(scene.value(), library, opt.target, Pose::Identity(), *method.value(), config);
  if (!rec.ok()) throw RestockError(rec.error());
  const Recognition& r = rec.value();
  WriteResult(opt, r, scene.value(), WithTargetTimes(times, r, t0));
  WriteRecognitionPictures(opt.out, cloud.value(), scene.value(), target_raw, *library.Find(opt.target), r, Eigen::Vector3d::Zero());
}

}  // namespace

void RunRecognizeJob(const RecognizeJobOptions& opt) {
  if (!opt.cloud.empty()) return RunRecorded(opt);
  const PipelineConfig file_config = opt.config.empty() ? PipelineConfig{} : LoadPipelineConfig(opt.config);
  auto method = MakeOpransac(opt.method);
  if (!method.ok()) throw RestockError(method.error());
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadReachableScenario(opt.scenario, opt.seed, paths);
  GlContext gl;
  // Calibrate the tray camera first (section 2.1); the pipeline uses the estimate.
  const SceneCalibration calibration = CalibrateScenarioCamera(scenario, 0, paths, gl);
  const Pose X_BC = calibration.X_BC;
  const SceneCapture capture = CaptureScene(std::move(scenario), paths, gl);
  const MujocoBackend& backend = *capture.backend;
  const DepthImage& depth = capture.frame.image;
  const PipelineConfig config = PipelineConfigForWorld(file_config, backend.world());

  const ProductCatalog& catalog = backend.world().scenario().catalogs.front();
  auto library = LibraryFromCatalog(catalog, config);
  if (!library.ok()) throw RestockError(library.error());
  const ModelLibrary& models = library.value();
  // The target's PC-model as sampled, for the picture of Figure 12 (none for an unknown label:
  // recognition then names the known ones).
  OrientedCloud target_raw;
  if (const ProductSpec* spec = catalog.Find(opt.target)) {
    auto pc = ReadPcModel(spec->pc_model_path);
    if (!pc.ok()) throw RestockError(pc.error());
    target_raw = pc.value();
  }
  StageTimes times;
  const auto t0 = std::chrono::steady_clock::now();
  auto scene = SegmentScene(depth, X_BC, config, &times);
  if (!scene.ok()) throw RestockError(scene.error());
  auto rec = RecognizeTarget(scene.value(), models, opt.target, X_BC, *method.value(), config);
  if (!rec.ok()) throw RestockError(rec.error());
  const Recognition& r = rec.value();
  WriteResult(opt, r, scene.value(), WithTargetTimes(times, r, t0), calibration,
              JudgeRecognition(backend.world(), scene.value(), r, catalog.Find(opt.target)));
  WriteRecognitionPictures(opt.out, Transform(Deproject(depth), X_BC), scene.value(), target_raw,
                *models.Find(opt.target), r, X_BC.translation());
}


}  // namespace restock
