#include "bench/recognition_bench.h"

#include <algorithm>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "batch/result_json.h"
#include "bench/common/bench_store.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "bench/recognition_report.h"
#include "core/common/wall_clock.h"
#include "core/perception/baselines.h"
#include "core/perception/recognizer.h"
#include "sim/scenario/repository_root.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/camera_calibration.h"
#include "sim/task/scene_capture.h"

namespace restock {
namespace {

std::vector<std::string> MethodList(const std::string& method) {
  if (method == "both") return {"paper", "fast"};
  if (method == "all") return {"paper", "fast", "vfh", "local"};
  return {method};
}

// Every method's recognizer on one model library, with what the baselines precompute from it.
class Recognizers {
 public:
  Recognizers(const std::vector<std::string>& methods, const ModelLibrary& models) : models_(models) {
    for (const auto& m : methods) {
      aligners_.emplace_back();
      if (m == "vfh") {
        auto views = VfhLibrary::Build(models, VfhConfig{});
        if (!views.ok()) throw RestockError(views.error());
        vfh_ = std::move(views).value();
      } else if (m == "local") {
        auto described = LocalLibrary::Build(models, LocalConfig{});
        if (!described.ok()) throw RestockError(described.error());
        local_ = std::move(described).value();
      } else {
        auto a = MakeOpransac(m);
        if (!a.ok()) throw RestockError(a.error());
        aligners_.back() = std::move(a).value();
      }
      names_.push_back(m);
    }
  }

  /// Method `m` looking for `target` in the scene.
  Expected<Recognition> Run(size_t m, const SceneSegmentation& scene, const std::string& target, const Pose& X_BC,
                            const PipelineConfig& config) const {
    if (names_[m] == "vfh") return RecognizeVfh(scene, models_, *vfh_, target, X_BC, config);
    if (names_[m] == "local") return RecognizeLocal(scene, models_, *local_, target, X_BC, config);
    return RecognizeTarget(scene, models_, target, X_BC, *aligners_[m], config);
  }

 private:
  const ModelLibrary& models_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Opransac>> aligners_;  // OPRANSAC's, per method (none for the baselines)
  std::optional<VfhLibrary> vfh_;
  std::optional<LocalLibrary> local_;
};

// A trial as the batch store keeps it: success is the right cluster recognized (Table 3's measure).
TrialRow StoreTrial(const RecognitionTrial& t, const std::string& method) {
  TrialRow row;
  row.target = t.absent ? t.target + " (absent)" : t.target;  // its own group: success is finding nothing
  row.method = method;
  row.success = t.correct;
  row.cause = t.correct ? "" : t.absent ? "false_positive" : !t.recognized ? "not_recognized" : "wrong_cluster";
  row.wall_s = t.t_scene;
  std::map<std::string, double> metrics = {{"fitness", t.fitness}, {"localized", t.localized},
                                           {"graspable", t.graspable}};
  if (t.error) metrics["pose_error_mm"] = 1000 * t.error->trans_m, metrics["pose_error_deg"] = t.error->rot_deg;
  row.metrics = MetricsText(metrics);
  return row;
}

// One segmented scene and the truth its trials are judged against.
struct JudgedScene {
  uint64_t seed = 0;
  std::optional<SceneSegmentation> scene;  // none when segmentation failed: every target unrecognized
  PipelineConfig config;                   // the pipeline's parameters for this world
  double seg_s = 0;
  std::vector<ProductTruth> truths;
  std::vector<int> cluster_instance;  // each cluster's true product instance (-1: none)
  int set = 0;

  /// The true label of a cluster's product, "none" for a cluster of no product of the set.
  std::string LabelOf(int cluster) const {
    const int inst = cluster >= 0 && cluster < static_cast<int>(cluster_instance.size()) ? cluster_instance[cluster] : -1;
    return inst < 0 || truths[inst].set_id != set ? std::string(kNoProduct) : truths[inst].label;
  }
};

// Each cluster's alignment with its true label; the pose it would give, for a cluster of the target.
void RecordClusters(const Recognition& r, const JudgedScene& js, const ProductSpec& spec, RecognitionTrial& trial) {
  for (size_t c = 0; c < r.per_cluster.size(); ++c) {
    const std::string l = js.LabelOf(static_cast<int>(c));
    const ClusterAlignment& a = r.per_cluster[c];
    trial.fitness_by_label[l] = std::max(trial.fitness_by_label[l], a.fitness);
    nlohmann::json jc = {{"label", l}, {"fitness", a.fitness}, {"score", a.score},
                         {"visible_fitness", a.visible_fitness}, {"coverage", a.coverage}};
    if (l == trial.target && a.score > 0) {
      Pose X = Pose::Identity();
      X.matrix() = a.X_CM.cast<double>();
      const PoseError e = ComputePoseError(spec, js.truths[js.cluster_instance[c]].X_BO, X);
      jc["pose_error"] = {{"trans_mm", e.trans_m * 1000}, {"rot_deg", e.rot_deg}};
    }
    trial.clusters.push_back(jc);
  }
}

// Method `m` asked for `target` in the scene, judged against the truth.
RecognitionTrial JudgeTarget(const Recognizers& recognizers, size_t m, const JudgedScene& js, const std::string& target,
                             bool absent, const ProductSpec& spec, const Pose& X_BC) {
  RecognitionTrial trial;
  trial.scene_seed = js.seed;
  trial.target = target;
  trial.absent = absent;
  trial.chosen = kUnrecognized;
  trial.t_scene = js.seg_s;
  if (js.scene) {
    auto rec = recognizers.Run(m, *js.scene, target, X_BC, js.config);
    if (!rec.ok()) throw RestockError(rec.error());
    const Recognition& r = rec.value();
    trial.fitness = r.fitness;
    trial.score = r.score;
    trial.recognized = r.recognized;
    trial.t_opransac = r.times.opransac;
    trial.t_icp = r.times.icp;
    trial.t_scene = js.seg_s + r.times.opransac + r.times.verify + r.times.icp;
    if (r.cluster >= 0) trial.chosen = js.LabelOf(r.cluster);
    RecordClusters(r, js, spec, trial);
    trial.correct = r.recognized && trial.chosen == target;
    if (trial.correct && !absent) {
      Pose X = Pose::Identity();
      X.matrix() = r.X_BO.cast<double>();
      trial.error = ComputePoseError(spec, js.truths[js.cluster_instance[r.cluster]].X_BO, X);
      trial.localized = Localized(spec, *trial.error);
    }
  }
  if (absent) trial.correct = !trial.recognized;  // right is finding nothing
  trial.graspable = Graspable(spec) && trial.recognized && !absent;
  return trial;
}

// Captures and segments scene `seed`, with the truth of its clusters.
JudgedScene SegmentJudgedScene(const std::string& scenario_file, uint64_t seed, int set, const Pose& X_BC,
                               const PipelineConfig& config, const WorldPaths& paths, GlContext& gl) {
  Scenario s = LoadScenario(scenario_file, paths.assets_dir);
  OverrideSeed(s, seed);
  const SceneCapture capture = CaptureScene(std::move(s), paths, gl);
  JudgedScene js;
  js.seed = seed;
  js.set = set;
  const auto t_seg = WallClock::now();
  const World& w = capture.backend->world();
  js.config = PipelineConfigForWorld(config, w);
  auto scene = SegmentScene(capture.frame.image, X_BC, js.config);
  js.seg_s = SecondsSince(t_seg);
  js.truths = TrueProductPoses(w);
  if (scene.ok()) {
    js.scene = std::move(scene).value();
    const auto specs = TrueProductSpecs(w);
    for (const auto& c : js.scene->clusters) js.cluster_instance.push_back(ClusterInstance(c, js.truths, specs));
  }
  return js;
}

// The catalog of the set and the robot's whole catalog (the other set's products too: asked for,
// they are absent targets, and every model is a rival in the identity check).
std::pair<ProductCatalog, ProductCatalog> SetAndKnownCatalogs(int set, const WorldPaths& paths) {
  auto catalog = LoadCatalog(CatalogPath(paths.assets_dir, set));
  if (!catalog.ok()) throw RestockError(catalog.error());
  auto other = LoadCatalog(CatalogPath(paths.assets_dir, 3 - set));
  if (!other.ok()) throw RestockError(other.error());
  ProductCatalog known = catalog.value();
  known.products.insert(known.products.end(), other.value().products.begin(), other.value().products.end());
  return {catalog.value(), known};
}

std::string RecognitionCommand(const RecognitionBenchOptions& opt, int scenes) {
  std::ostringstream command;
  command << "restock bench recognition --set " << opt.set << " --scenes " << scenes << " --seed " << opt.seed
          << " --method " << opt.method << (opt.present_only ? " --present-only" : "")
          << (opt.scenario.empty() ? "" : " --scenario " + opt.scenario) << (opt.config.empty() ? "" : " --config " + opt.config);
  return command.str();
}

// The methods side by side, and fast's speed-up over paper when both ran; added to `out`.
void CompareMethods(const std::vector<std::string>& methods, const std::vector<nlohmann::json>& js, nlohmann::json& out) {
  if (js.size() > 2) {
    std::cout << "\n## all methods on the same scenes\n\n";
    MarkdownTable table{{"method", "success", "chosen right (Table 2)", "false positives", "unrecognized",
                         "localized (graspable)", "absent found", "whole scene median [s]"},
                        {}};
    for (const auto& j : js)
      table.rows.push_back({j["method"].get<std::string>(), Percent(j["success_rate"]), Percent(j["chosen_right_rate"]),
                            Percent(j["false_positive_rate"]), Percent(j["unrecognized_rate"]),
                            Percent(j["localized_rate"]), Percent(j["absent_false_positive_rate"]),
                            Fixed(j["time_s"]["scene"]["median"].get<double>(), 3)});
    PrintTable(std::cout, table);
    out["methods"] = js;
  }
  if (methods.size() >= 2 && methods[0] == "paper" && methods[1] == "fast") {
    const double paper = js[0]["time_s"]["opransac"]["median"], fast = js[1]["time_s"]["opransac"]["median"];
    const double ps = js[0]["time_s"]["scene"]["median"], fs = js[1]["time_s"]["scene"]["median"];
    std::cout << "\nspeed-up of fast over paper on the same scenes: OPRANSAC median x" << Fixed(paper / std::max(fast, 1e-9), 1)
              << ", whole scene median x" << Fixed(ps / std::max(fs, 1e-9), 1) << "\n";
    out["compared_with"] = js[0];
    out["speedup_opransac_median"] = paper / std::max(fast, 1e-9);
    out["speedup_scene_median"] = ps / std::max(fs, 1e-9);
  }
}

}  // namespace

void RunRecognitionBench(const RecognitionBenchOptions& opt) {
  if (opt.set != 1 && opt.set != 2) ThrowInvalid("--set must be 1 or 2, got " + std::to_string(opt.set));
  const int scenes = opt.scenes > 0 ? opt.scenes : (opt.set == 1 ? 50 : 20);
  const PipelineConfig config = opt.config.empty() ? PipelineConfig{} : LoadPipelineConfig(opt.config);
  const std::vector<std::string> methods = MethodList(opt.method);
  const WorldPaths paths = DefaultWorldPaths();
  const std::string scenario_file =
      opt.scenario.empty() ? RepositoryRoot() + "/scenes/bench_set" + std::to_string(opt.set) + ".yaml" : opt.scenario;
  const auto [catalog, known] = SetAndKnownCatalogs(opt.set, paths);
  auto library = LibraryFromCatalog(known, config);
  if (!library.ok()) throw RestockError(library.error());
  const Recognizers recognizers(methods, library.value());  // every one on the same segmented scenes
  std::vector<RecognitionReportInput> reports(methods.size());
  for (size_t m = 0; m < methods.size(); ++m) {
    reports[m] = {methods[m], {}, {}, opt.set, scenes};
    for (const auto& p : catalog.products) reports[m].labels.push_back(p.label);  // the paper's order
  }
  std::cout << "# restock bench recognition: set " << opt.set << ", scenes " << opt.seed << ".." << opt.seed + scenes - 1
            << " of " << scenario_file << ", " << std::thread::hardware_concurrency() << " hardware threads\n";
  // Every finished trial is appended to <out>/trials_set<N>_<method>.jsonl at once.
  std::vector<JsonLines> logs(methods.size());
  if (!opt.out.empty())
    for (size_t m = 0; m < methods.size(); ++m)
      logs[m] = JsonLines(opt.out, "trials_set" + std::to_string(opt.set) + "_" + methods[m] + ".jsonl");
  BenchStore store(opt.out, "bench-recognition", RecognitionCommand(opt, scenes));
  GlContext gl;
  // Calibrate the tray camera once, as an installer would, and use the estimate throughout.
  const SceneCalibration calibration = CalibrateScenarioCamera(LoadScenario(scenario_file, paths.assets_dir), 0, paths, gl);
  std::cout << "camera calibration (section 2.1): error " << Fixed(calibration.trans_error_m * 1000, 2) << " mm, "
            << Fixed(calibration.rot_error_deg, 2) << " deg against the true pose\n";
  for (int k = 0; k < scenes; ++k) {
    store.Start();
    const JudgedScene js = SegmentJudgedScene(scenario_file, opt.seed + k, opt.set, calibration.X_BC, config, paths, gl);
    std::vector<std::string> targets;  // the set's products on the tray
    for (const auto& t : js.truths)
      if (t.role != "shelf" && t.set_id == opt.set && std::find(targets.begin(), targets.end(), t.label) == targets.end())
        targets.push_back(t.label);
    // Every known product not on the tray is asked for too: finding it is a false positive.
    std::vector<std::string> asked = targets;
    for (const auto& p : known.products)
      if (!opt.present_only && std::find(targets.begin(), targets.end(), p.label) == targets.end()) asked.push_back(p.label);
    std::vector<TrialRow> scene_trials;
    for (size_t m = 0; m < methods.size(); ++m)
      for (const auto& target : asked) {
        const bool absent = std::find(targets.begin(), targets.end(), target) == targets.end();
        RecognitionTrial trial = JudgeTarget(recognizers, m, js, target, absent, *known.Find(target), calibration.X_BC);
        logs[m].Append(TrialJson(trial));
        scene_trials.push_back(StoreTrial(trial, methods[m]));
        reports[m].trials.push_back(std::move(trial));
      }
    store.Record(scenario_file, opt.seed + k, {{"set", std::to_string(opt.set)}, {"method", opt.method}}, scene_trials);
    std::cerr << "scene " << k + 1 << "/" << scenes << ": " << (js.scene ? js.scene->clusters.size() : 0) << " clusters, "
              << targets.size() << " targets\n";
  }
  std::vector<nlohmann::json> js;
  for (const auto& r : reports) js.push_back(ReportRecognition(r, opt.out));
  nlohmann::json out = js.size() > 1 ? js[1] : js.back();  // fast, when compared with others
  CompareMethods(methods, js, out);
  out["calibration"] = {{"trans_error_mm", calibration.trans_error_m * 1000}, {"rot_error_deg", calibration.rot_error_deg}};
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
