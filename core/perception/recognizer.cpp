#include "core/perception/recognizer.h"
#include "core/common/wall_clock.h"

#include "core/io/pcd_io.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "core/geometry/depth_filters.h"
#include "core/perception/features.h"
#include "core/perception/icp.h"
#include "core/perception/resting_poses.h"

namespace restock {
namespace {

using Clock = WallClock;

}  // namespace

std::optional<ClusterAlignment> RefineAndScore(const DescribedCloud& model, const DescribedCloud& cluster,
                                               ClusterAlignment c, const Eigen::Matrix4f& X0,
                                               const Viewpoint& view, const PipelineConfig& config) {
  IcpConfig quick = config.icp;
  quick.max_iterations = config.verify.icp_iterations;
  auto icp = RefineIcp(VisibleSide(model.cloud, X0, view), cluster.cloud, X0, quick);
  if (!icp.ok()) return std::nullopt;
  const Eigen::Matrix4f X =
      config.verify.rest_on_support ? RestOnSupport(model.cloud, icp.value().X_CM, view) : icp.value().X_CM;
  const AlignmentScore v = ScoreAlignment(model.cloud, cluster.cloud, X, view, config.verify.radius_m);
  c.X_CM = X;
  c.visible_fitness = v.visible_fitness;
  c.coverage = v.coverage;
  c.score = v.score();
  return c;
}

namespace {

// A cluster's coarse poses that verification refines, best coarse score first: the same for the
// target and for its rivals, so a model's verified score on a cluster does not depend on which
// target asked.
auto PosesToRefine(const ClusterAlignment& coarse, const VerifyConfig& verify) {
  auto poses = coarse.alternatives;
  if (poses.empty()) poses.push_back(coarse.X_CM);
  if (static_cast<int>(poses.size()) > verify.refined_poses) poses.resize(verify.refined_poses);
  return poses;
}

// The best verified score of `model` on one cluster: OPRANSAC on it alone, each kept pose refined.
double VerifiedScoreOn(const DescribedCloud& model, const std::vector<DescribedCloud>& one_cluster,
                       const Opransac& opransac, const Viewpoint& view, const PipelineConfig& config) {
  const DescribedCloud& cluster = one_cluster.front();
  auto a = opransac.Run(model, one_cluster, config.opransac, view);
  if (!a.ok() || a.value().per_cluster.empty() || a.value().per_cluster[0].score <= 0) return 0;
  const ClusterAlignment& coarse = a.value().per_cluster[0];
  double best = 0;
  for (const auto& X : PosesToRefine(coarse, config.verify))
    if (auto c = RefineAndScore(model, cluster, coarse, X, view, config)) best = std::max(best, c->score);
  return best;
}

// Whether the target's model explains cluster `j` best among the library's (within the identity
// tolerance), and otherwise the model that explains it better.
struct IdentityVerdict {
  bool passed = true;
  std::string rival;
  double rival_score = 0;
};
IdentityVerdict CheckIdentity(const SceneSegmentation& scene, const ModelLibrary& models, const std::string& target,
                              int j, double own_score, const Opransac& opransac, const PipelineConfig& config);

}  // namespace

std::optional<double> VerificationCache::Find(const std::string& method, int cluster, const std::string& label) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = scores_.find({method, cluster, label});
  return it == scores_.end() ? std::nullopt : std::optional<double>(it->second);
}

void VerificationCache::Put(const std::string& method, int cluster, const std::string& label, double score) {
  const std::lock_guard<std::mutex> lock(mutex_);
  scores_[{method, cluster, label}] = score;
}

Status ModelLibrary::Add(const std::string& label, const OrientedCloud& pc_model, const PipelineConfig& config) {
  if (pc_model.normals.size() != pc_model.points.size())
    return MakeError(ErrorCode::kInvalidArgument, "PC-model '" + label + "' has no normals (sample it from its mesh)");
  auto prepared = PrepareForMatching(pc_model, config, std::nullopt);
  if (!prepared.ok())
    return MakeError(prepared.error().code, "PC-model '" + label + "': " + prepared.error().message);
  models_[label] = std::move(prepared).value();
  return Status::Ok();
}

const DescribedCloud* ModelLibrary::Find(const std::string& label) const {
  const auto it = models_.find(label);
  return it == models_.end() ? nullptr : &it->second;
}

std::vector<std::string> ModelLibrary::Labels() const {
  std::vector<std::string> out;
  for (const auto& kv : models_) out.push_back(kv.first);
  return out;
}

namespace {

// Stages 1-6 on a cloud whose flying pixels are already filtered.
Expected<SceneSegmentation> SegmentFiltered(const PointCloud& cloud_B, const Eigen::Vector3f& camera_B,
                                            const Eigen::Vector3f& up_B, const PipelineConfig& config,
                                            StageTimes* times) {
  StageTimes local;
  StageTimes& t = times ? *times : local;
  SceneSegmentation s;
  s.view = Viewpoint(camera_B);
  auto t0 = Clock::now();
  auto kept = PassThrough(cloud_B, config.pass_through);
  if (!kept.ok()) return kept.error();
  s.after_pass_through = std::move(kept).value();
  t.pass_through = SecondsSince(t0);

  t0 = Clock::now();
  auto plane = SegmentPlane(s.after_pass_through, config.plane, up_B, config.opransac.seed);
  if (!plane.ok()) return plane.error();
  s.plane = plane.value().coefficients;
  s.view.support_plane = s.plane;
  s.above_plane = std::move(plane.value().above);
  t.plane = SecondsSince(t0);

  t0 = Clock::now();
  auto clusters = ExtractClusters(s.above_plane, config.cluster);
  if (!clusters.ok()) return clusters.error();
  s.clusters = std::move(clusters).value();
  t.clusters = SecondsSince(t0);

  t0 = Clock::now();
  s.described.resize(s.clusters.size());
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < static_cast<int>(s.clusters.size()); ++j) {
    OrientedCloud raw;
    raw.points = s.clusters[j];
    auto d = PrepareForMatching(raw, config, camera_B);
    // A cluster too thin to describe stays in the list, empty, so indices keep matching.
    if (d.ok()) s.described[j] = std::move(d).value();
  }
  t.describe_clusters = SecondsSince(t0);
  return s;
}

}  // namespace

Expected<SceneSegmentation> SegmentCloud(const PointCloud& cloud_B, const Eigen::Vector3f& camera_B,
                                         const Eigen::Vector3f& up_B, const PipelineConfig& config,
                                         StageTimes* times) {
  if (cloud_B.height <= 1 || config.pass_through.speckle_max_px == 0)
    return SegmentFiltered(cloud_B, camera_B, up_B, config, times);
  PointCloud filtered = cloud_B;
  FilterSpeckles(filtered, config.pass_through.speckle_max_px, config.pass_through.speckle_jump_m);
  return SegmentFiltered(filtered, camera_B, up_B, config, times);
}

Expected<SceneSegmentation> SegmentScene(const DepthImage& depth, const Pose& X_BC, const PipelineConfig& config,
                                         StageTimes* times) {
  if (depth.depth_m.empty() || depth.intrinsics.width <= 0)
    return MakeError(ErrorCode::kInvalidArgument, "depth frame is empty");
  auto filtered = std::make_shared<DepthImage>(depth);
  if (config.pass_through.speckle_max_px > 0)
    FilterSpeckles(*filtered, config.pass_through.speckle_max_px, config.pass_through.speckle_jump_m);
  if (config.pass_through.veil_radius_px > 0)
    RemoveVeils(*filtered, config.pass_through.veil_radius_px, config.pass_through.veil_jump_m);
  const PointCloud cloud_B = Transform(Deproject(*filtered), X_BC);
  const Eigen::Vector3f camera_B = X_BC.translation().cast<float>();
  // Without extrinsics (X_BC = I) "up" is towards the camera, i.e. -z of the optical frame.
  const bool identity = X_BC.isApprox(Pose::Identity());
  const Eigen::Vector3f up_B = identity ? Eigen::Vector3f(0, 0, -1) : Eigen::Vector3f::UnitZ();
  auto scene = SegmentFiltered(cloud_B, camera_B, up_B, config, times);
  if (!scene.ok()) return scene;
  // The frame itself judges what the camera could have seen (occlusion-aware scores).
  scene.value().view.depth = std::move(filtered);
  scene.value().view.X_CS = Eigen::Isometry3f(X_BC.inverse().matrix().cast<float>());
  return scene;
}

namespace {

IdentityVerdict CheckIdentity(const SceneSegmentation& scene, const ModelLibrary& models, const std::string& target,
                              int j, double own_score, const Opransac& opransac, const PipelineConfig& config) {
  const std::vector<std::string> labels = models.Labels();
  std::vector<double> rival(labels.size(), 0);
  std::vector<int> missing;
  for (int m = 0; m < static_cast<int>(labels.size()); ++m) {
    if (labels[m] == target) continue;
    if (auto known = scene.verified->Find(opransac.Name(), j, labels[m])) rival[m] = *known;
    else missing.push_back(m);
  }
  const std::vector<DescribedCloud> chosen = {scene.described[j]};  // copied once, not per model
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < static_cast<int>(missing.size()); ++k)
    rival[missing[k]] = VerifiedScoreOn(*models.Find(labels[missing[k]]), chosen, opransac, scene.view, config);
  for (int m : missing) scene.verified->Put(opransac.Name(), j, labels[m], rival[m]);
  IdentityVerdict v;
  const auto best = std::max_element(rival.begin(), rival.end());
  if (*best > own_score / (1 - config.verify.identity_tolerance)) {
    v.passed = false;
    v.rival = labels[best - rival.begin()];
    v.rival_score = *best;
  }
  return v;
}

}  // namespace

Expected<Recognition> RecognizeTarget(const SceneSegmentation& scene, const ModelLibrary& models,
                                      const std::string& target, const Pose& X_BC, const Opransac& opransac,
                                      const PipelineConfig& config) {
  const DescribedCloud* model = models.Find(target);
  if (!model) {
    std::string known;
    for (const auto& l : models.Labels()) known += (known.empty() ? "" : ", ") + l;
    return MakeError(ErrorCode::kNotFound, "target '" + target + "' is not among the PC-models (" + known + ")");
  }
  Recognition r;
  r.target = target;
  auto t0 = Clock::now();
  const Viewpoint& view = scene.view;
  auto aligned = opransac.Run(*model, scene.described, config.opransac, view);
  if (!aligned.ok()) return aligned.error();
  r.times.opransac = SecondsSince(t0);
  OpransacResult a = aligned.value();
  const std::vector<ClusterAlignment> coarse = a.per_cluster;  // before any verification refines them
  t0 = Clock::now();
  if (opransac.VerifiesCandidates() && config.verify.candidates > 0) {
    // Ours: refine the best few candidate clusters with a short ICP and choose by the refined
    // visible fitness x coverage at a tight radius, where similar boxes differ.
    std::vector<int> order;
    for (size_t j = 0; j < a.per_cluster.size(); ++j)
      if (a.per_cluster[j].score > 0) order.push_back(static_cast<int>(j));
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return a.per_cluster[x].score > a.per_cluster[y].score; });
    if (static_cast<int>(order.size()) > config.verify.candidates) order.resize(config.verify.candidates);
    // Every kept pose of every candidate is refined and scored independently (in parallel, so
    // the result does not depend on the thread count), then the best per cluster is kept.
    std::vector<std::pair<int, Eigen::Matrix4f>> jobs;
    for (int j : order)
      for (const auto& X : PosesToRefine(a.per_cluster[j], config.verify)) jobs.emplace_back(j, X);
    std::vector<std::optional<ClusterAlignment>> refined(jobs.size());
#pragma omp parallel for schedule(dynamic)
    for (int k = 0; k < static_cast<int>(jobs.size()); ++k) {
      const auto& [j, X0] = jobs[k];
      refined[k] = RefineAndScore(*model, scene.described[j], a.per_cluster[j], X0, view, config);
    }
    std::vector<ClusterAlignment> best(a.per_cluster.size());
    for (size_t k = 0; k < jobs.size(); ++k)
      if (refined[k] && refined[k]->score > best[jobs[k].first].score) best[jobs[k].first] = *refined[k];
    for (int j : order) {
      a.per_cluster[j] = best[j];
      // The target's own score there is what a rival's check would compute for it: kept for the
      // other targets' identity checks.
      if (scene.verified) scene.verified->Put(opransac.Name(), j, target, best[j].score);
    }
    for (size_t j = 0; j < a.per_cluster.size(); ++j)
      if (std::find(order.begin(), order.end(), static_cast<int>(j)) == order.end()) a.per_cluster[j].score = 0;
    a = ChooseCluster(std::move(a.per_cluster), config.opransac.fitness_threshold);
    if (a.recognized && config.verify.identity_check) {
      // The cluster must look most like the target: every other model is verified on it too.
      // Candidates are tried best first, and the first the target's model explains best is taken:
      // a look-alike's cluster may outscore the target's own (a 1 cm larger box on a pose the
      // short ICP left 2 deg off), and it is the look-alike's. Each (cluster, model) pair is
      // verified once per scene, whichever target asks.
      std::vector<int> ranked;  // the chosen cluster, then the other candidates above delta_fit
      for (int j : order)
        if (j != a.cluster && a.per_cluster[j].score > config.opransac.fitness_threshold) ranked.push_back(j);
      std::stable_sort(ranked.begin(), ranked.end(),
                       [&](int x, int y) { return a.per_cluster[x].score > a.per_cluster[y].score; });
      ranked.insert(ranked.begin(), a.cluster);
      const IdentityVerdict first = CheckIdentity(scene, models, target, ranked.front(), a.per_cluster[ranked.front()].score,
                                                  opransac, config);
      IdentityVerdict verdict = first;
      int chosen = ranked.front();
      for (size_t k = 1; k < ranked.size() && !verdict.passed; ++k) {
        chosen = ranked[k];
        verdict = CheckIdentity(scene, models, target, chosen, a.per_cluster[chosen].score, opransac, config);
      }
      if (verdict.passed) {
        if (chosen != a.cluster) {
          a.cluster = chosen;
          a.score = a.per_cluster[chosen].score;
          a.fitness = a.per_cluster[chosen].fitness;
          a.X_CM = a.per_cluster[chosen].X_CM;
        }
      } else {
        a.recognized = false;
        r.rival = first.rival;
        r.rival_score = first.rival_score;
      }
    }
  }
  r.times.verify = SecondsSince(t0);
  r.per_cluster = a.per_cluster;
  r.fitness = a.fitness;
  r.score = a.score;
  r.cluster = a.cluster;
  r.recognized = a.recognized;
  if (a.cluster < 0) return r;
  r.cluster_points = scene.clusters[a.cluster].size();
  r.X_BO_coarse = coarse[a.cluster].X_CM;  // OPRANSAC's own pose; clusters are in the base frame
  t0 = Clock::now();
  auto refined = RefineIcp(VisibleSide(model->cloud, a.X_CM, view), scene.described[a.cluster].cloud, a.X_CM, config.icp);
  if (!refined.ok()) return refined.error();
  r.times.icp = SecondsSince(t0);
  r.X_BO = refined.value().X_CM;
  // Ours, as in verification: the final pose stands on the support too (`paper` keeps ICP's own).
  if (opransac.VerifiesCandidates() && config.verify.rest_on_support) r.X_BO = RestOnSupport(model->cloud, r.X_BO, view);
  r.icp_iterations = refined.value().iterations;
  r.X_CO = X_BC.inverse().matrix().cast<float>() * r.X_BO;
  return r;
}

Expected<ModelLibrary> LibraryFromCatalog(const ProductCatalog& catalog, const PipelineConfig& config) {
  ModelLibrary library;
  for (const auto& p : catalog.products) {
    auto pc = ReadPcModel(p.pc_model_path);
    if (!pc.ok()) return pc.error();
    if (Status s = library.Add(p.label, pc.value(), config); !s.ok()) return s.error();
  }
  return library;
}

}  // namespace restock
