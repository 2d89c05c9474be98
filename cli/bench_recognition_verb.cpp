// `restock bench recognition`: the paper's recognition tables (1-3, 8, 9) for our world, scored
// against ground truth, for one OPRANSAC method or both side by side on the same scenes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "batch/result_json.h"
#include "core/common/wall_clock.h"
#include "cli/bench_context.h"
#include "cli/verbs.h"
#include "core/common/statistics.h"
#include "core/io/pcd_io.h"
#include "core/perception/baselines.h"
#include "core/perception/recognizer.h"
#include "core/viz/picture.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/camera_calibration.h"
#include "sim/task/scene_capture.h"
#include "sim/judge/scoring.h"
#include "cli/bench_store.h"

namespace restock {
namespace {

using Clock = WallClock;

struct BenchOptions {
  int set = 2;
  int scenes = 0;  // 0: the paper's count (50 for set 1, 20 for set 2)
  uint64_t seed = 1;
  std::string method = "fast";
  std::string scenario;  // default: scenes/bench_set<N>.yaml
  std::string config;
  std::string json;
  std::string out;
  bool present_only = false;  // the paper's protocol: only products on the tray are asked for
};

constexpr const char* kUnrecognized = "UR";
constexpr const char* kNoProduct = "none";

// One target's outcome in one scene.
struct Trial {
  uint64_t scene_seed = 0;
  std::string target, chosen;  // chosen: the chosen cluster's true label, "none", or "UR"
  bool absent = false;         // the target is not on the tray: correct is finding nothing
  bool recognized = false, correct = false, graspable = false, localized = false;
  double fitness = 0, score = 0, t_scene = 0, t_opransac = 0, t_icp = 0;
  std::optional<PoseError> error;
  std::map<std::string, double> fitness_by_label;  // best fitness over clusters of each true label
  nlohmann::json clusters = nlohmann::json::array();  // per cluster: its true label and scores
};

nlohmann::json TrialJson(const Trial& t) {
  nlohmann::json j = {{"scene_seed", t.scene_seed}, {"target", t.target}, {"absent", t.absent}, {"chosen", t.chosen},
                      {"recognized", t.recognized}, {"correct", t.correct}, {"fitness", t.fitness},
                      {"score", t.score}, {"localized", t.localized},
                      {"time_s", {{"scene", t.t_scene}, {"opransac", t.t_opransac}, {"icp", t.t_icp}}}};
  if (t.error) j["pose_error"] = {{"trans_mm", t.error->trans_m * 1000}, {"rot_deg", t.error->rot_deg}};
  j["clusters"] = t.clusters;
  return j;
}

// A trial as the batch store keeps it: success is the right cluster recognized (Table 3's measure).
TrialRow StoreTrial(const Trial& t, const std::string& method) {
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

nlohmann::json ToJson(const Summary& s) {
  return {{"min", s.min}, {"median", s.median}, {"mean", s.mean}, {"max", s.max}};
}

struct MethodReport {
  std::string method;
  std::vector<Trial> trials;
};

std::string Pct(double x) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << 100 * x;
  return o.str();
}

// A markdown table's header row and rule.
void PrintTableHeader(const std::string& first, const std::vector<std::string>& columns) {
  std::cout << "| " << first << " |";
  for (const auto& c : columns) std::cout << " " << c << " |";
  std::cout << "\n|---|";
  for (size_t k = 0; k < columns.size(); ++k) std::cout << "---|";
  std::cout << "\n";
}

// Markdown tables and the JSON record of one method's trials.
nlohmann::json Report(const MethodReport& r, const std::vector<std::string>& labels, int set, int scenes,
                      const std::string& out_dir) {
  const auto& T = r.trials;
  std::vector<std::string> columns = labels;
  columns.push_back(kNoProduct);
  columns.push_back(kUnrecognized);
  std::map<std::string, std::map<std::string, int>> counts, counts_any;
  std::map<std::string, std::map<std::string, std::vector<double>>> fit;
  std::map<std::string, int> per_target;
  int correct = 0, fp = 0, ur = 0, graspable = 0, localized = 0, absent = 0, absent_found = 0;
  int chosen_right = 0;  // Table 2's aggregate: the target's own cluster chosen, whatever its fitness
  std::map<std::string, int> absent_found_on;  // the true label of the cluster an absent target was found on
  std::vector<double> ts, to, ti, trans, rot;
  size_t present = 0;
  for (const auto& t : T) {
    if (t.absent) {
      ++absent;
      absent_found += t.recognized;
      if (t.recognized) ++absent_found_on[t.chosen];
      continue;
    }
    ++present;
    per_target[t.target]++;
    counts[t.target][t.recognized ? t.chosen : kUnrecognized]++;
    counts_any[t.target][t.chosen == kUnrecognized ? kNoProduct : t.chosen]++;
    for (const auto& kv : t.fitness_by_label) fit[t.target][kv.first].push_back(kv.second);
    correct += t.correct;
    chosen_right += t.chosen == t.target;
    fp += t.recognized && !t.correct;
    ur += !t.recognized;
    graspable += t.graspable;
    localized += t.localized;
    ts.push_back(t.t_scene);
    to.push_back(t.t_opransac);
    ti.push_back(t.t_icp);
    if (t.correct && t.error) {
      trans.push_back(t.error->trans_m * 1000);
      rot.push_back(t.error->rot_deg);
    }
  }
  const double n = std::max<size_t>(1, present);
  const double absent_fp_rate = absent ? double(absent_found) / absent : 0.0;
  std::cout << "\n## method `" << r.method << "`, set " << set << ", " << scenes << " scenes, " << present
            << " recognitions of targets on the tray, " << absent << " of targets not on it\n\n";
  std::cout << "success " << Pct(correct / n) << "%, false positives " << Pct(fp / n) << "%, unrecognized "
            << Pct(ur / n) << "%, localized " << Pct(graspable ? double(localized) / graspable : 0)
            << "% of " << graspable << " graspable-target recognitions\n";
  std::cout << "chosen cluster right regardless of fitness (Table 2's aggregate, the paper's 87.71% on set 1): "
            << Pct(chosen_right / n) << "%\n";
  std::cout << "absent targets: " << absent_found << " of " << absent << " \"found\" (absent_false_positive_rate "
            << Pct(absent_fp_rate) << "%)";
  for (const auto& [label, count] : absent_found_on) std::cout << (label == absent_found_on.begin()->first ? "; on " : ", ") << label << " " << count;
  std::cout << "\n\n";
  // Table 1 (and Tables 4-6 for the robustness scenes): "none" holds clusters of no set product,
  // such as a distractor.
  std::vector<std::string> fit_columns = labels;
  fit_columns.push_back(kNoProduct);
  std::cout << "Mean OPRANSAC fitness (Tables 1, 4-6): PC-model (row) on clusters of each product (column)\n\n";
  PrintTableHeader("model", fit_columns);
  for (const auto& row : labels) {
    if (!per_target.count(row)) continue;
    std::cout << "| " << row << " |";
    for (const auto& col : fit_columns) {
      const auto& v = fit[row][col];
      if (v.empty()) { std::cout << " - |"; continue; }
      double s = 0;
      for (double x : v) s += x;
      std::cout << " " << std::fixed << std::setprecision(3) << s / v.size() << " |";
    }
    std::cout << "\n";
  }
  // Tables 2/3/9: counts of the chosen cluster, and the confusion matrix with unrecognized.
  auto matrix = [&](const std::string& title, std::map<std::string, std::map<std::string, int>>& m, bool rates) {
    std::cout << "\n" << title << "\n\n";
    PrintTableHeader("target", columns);
    for (const auto& row : labels) {
      if (!per_target.count(row)) continue;
      std::cout << "| " << row << " |";
      for (const auto& c : columns) {
        const int v = m[row][c];
        if (rates) std::cout << " " << std::fixed << std::setprecision(2) << double(v) / per_target[row] << " |";
        else std::cout << " " << v << " |";
      }
      std::cout << "\n";
    }
  };
  matrix("Chosen cluster, regardless of fitness (Table 2)", counts_any, false);
  matrix("Confusion matrix with fitness > delta_fit, UR = unrecognized (Tables 3 and 9)", counts, true);
  const Summary s_scene = Summarize(ts), s_op = Summarize(to), s_icp = Summarize(ti);
  std::cout << "\nExecution times per recognition [s] (Table 8)\n\n| step | min | median | mean | max |\n|---|---|---|---|---|\n";
  for (auto [name, st] : {std::pair<const char*, Summary>{"whole scene", s_scene}, {"OPRANSAC", s_op}, {"ICP", s_icp}})
    std::cout << "| " << name << " | " << std::setprecision(3) << st.min << " | " << st.median << " | " << st.mean
              << " | " << st.max << " |\n";
  const Summary s_trans = Summarize(trans), s_rot = Summarize(rot);
  std::cout << "\nPose error of correct recognitions: median " << std::setprecision(2) << s_trans.median << " mm, "
            << s_rot.median << " deg (symmetry-aware)\n";

  // Heatmap of the confusion matrix.
  if (!out_dir.empty()) {
    const int cell = 44, left = 110, top = 40;
    std::vector<std::string> rows;
    for (const auto& l : labels)
      if (per_target.count(l)) rows.push_back(l);
    Image img(left + cell * static_cast<int>(columns.size()) + 10, top + cell * static_cast<int>(rows.size()) + 10,
              {255, 255, 255});
    for (size_t c = 0; c < columns.size(); ++c)
      DrawText(img, left + static_cast<int>(c) * cell + 4, 14, columns[c].substr(0, 6), {0, 0, 0}, 1);
    for (size_t r2 = 0; r2 < rows.size(); ++r2) {
      DrawText(img, 6, top + static_cast<int>(r2) * cell + cell / 2 - 4, rows[r2], {0, 0, 0}, 1);
      for (size_t c = 0; c < columns.size(); ++c) {
        const double v = double(counts[rows[r2]][columns[c]]) / per_target[rows[r2]];
        const Rgb colour = v <= 0 ? Rgb{250, 250, 250} : Turbo(0.25 + 0.75 * v);  // empty cells white
        for (int y = 0; y < cell - 2; ++y)
          for (int x = 0; x < cell - 2; ++x) img.Set(left + static_cast<int>(c) * cell + x, top + static_cast<int>(r2) * cell + y, colour);
        char txt[16];
        std::snprintf(txt, sizeof(txt), "%.2f", v);
        DrawText(img, left + static_cast<int>(c) * cell + 6, top + static_cast<int>(r2) * cell + cell / 2 - 4, txt,
                 v > 0.6 ? Rgb{255, 255, 255} : Rgb{0, 0, 0}, 1);
      }
    }
    std::filesystem::create_directories(out_dir);
    const Status st = WritePng(img, out_dir + "/confusion_set" + std::to_string(set) + "_" + r.method + ".png");
    if (!st.ok()) throw RestockError(st.error());
  }

  nlohmann::json j;
  j["method"] = r.method;
  j["set"] = set;
  j["scenes"] = scenes;
  j["recognitions"] = present;
  j["absent_recognitions"] = absent;
  j["absent_false_positive_rate"] = absent_fp_rate;
  j["success_rate"] = correct / n;
  j["chosen_right_rate"] = chosen_right / n;
  j["false_positive_rate"] = fp / n;
  j["unrecognized_rate"] = ur / n;
  j["localized_rate"] = graspable ? double(localized) / graspable : 0.0;
  j["localized_over"] = "recognitions of targets narrower than the 55 mm gripper";
  nlohmann::json confusion;
  for (const auto& row : labels) {
    if (!per_target.count(row)) continue;
    for (const auto& c : columns) confusion[row][c] = double(counts[row][c]) / per_target[row];
  }
  j["confusion"] = confusion;
  j["time_s"] = {{"scene", ToJson(s_scene)}, {"opransac", ToJson(s_op)}, {"icp", ToJson(s_icp)}};
  j["pose_error"] = {{"trans_mm_median", s_trans.median}, {"rot_deg_median", s_rot.median}};
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : T) trials.push_back(TrialJson(t));
  j["trials"] = trials;
  return j;
}

void RunBench(const BenchOptions& opt) {
  if (opt.set != 1 && opt.set != 2) ThrowInvalid("--set must be 1 or 2, got " + std::to_string(opt.set));
  const int scenes = opt.scenes > 0 ? opt.scenes : (opt.set == 1 ? 50 : 20);
  const PipelineConfig config = opt.config.empty() ? PipelineConfig{} : LoadPipelineConfig(opt.config);
  const std::vector<std::string> methods = opt.method == "both"  ? std::vector<std::string>{"paper", "fast"}
                                         : opt.method == "all" ? std::vector<std::string>{"paper", "fast", "vfh", "local"}
                                                               : std::vector<std::string>{opt.method};
  const WorldPaths paths = DefaultWorldPaths();
  const std::string scenario_file =
      opt.scenario.empty() ? RepositoryRoot() + "/scenes/bench_set" + std::to_string(opt.set) + ".yaml" : opt.scenario;
  auto catalog = LoadCatalog(CatalogPath(paths.assets_dir, opt.set));
  if (!catalog.ok()) throw RestockError(catalog.error());
  // The other set's products are in the robot's catalog too: asked for, they are absent targets
  // (a scene holding its whole set has no other), and every model is a rival in the identity check.
  auto other = LoadCatalog(CatalogPath(paths.assets_dir, 3 - opt.set));
  if (!other.ok()) throw RestockError(other.error());
  ProductCatalog known = catalog.value();
  known.products.insert(known.products.end(), other.value().products.begin(), other.value().products.end());
  auto library = LibraryFromCatalog(known, config);
  if (!library.ok()) throw RestockError(library.error());
  const ModelLibrary& models = library.value();
  // One recognizer per method, every one on the same segmented scenes.
  using Recognize = std::function<Expected<Recognition>(const SceneSegmentation&, const std::string&, const Pose&,
                                                        const PipelineConfig&)>;
  std::vector<Recognize> recognizers;
  std::vector<std::unique_ptr<Opransac>> aligners;
  std::optional<VfhLibrary> vfh_views;
  std::optional<LocalLibrary> local_models;
  for (const auto& m : methods) {
    if (m == "vfh") {
      auto views = VfhLibrary::Build(models, VfhConfig{});
      if (!views.ok()) throw RestockError(views.error());
      vfh_views = std::move(views).value();
      recognizers.push_back([&](const SceneSegmentation& s, const std::string& t, const Pose& X, const PipelineConfig& c) {
        return RecognizeVfh(s, models, *vfh_views, t, X, c);
      });
    } else if (m == "local") {
      auto described = LocalLibrary::Build(models, LocalConfig{});
      if (!described.ok()) throw RestockError(described.error());
      local_models = std::move(described).value();
      recognizers.push_back([&](const SceneSegmentation& s, const std::string& t, const Pose& X, const PipelineConfig& c) {
        return RecognizeLocal(s, models, *local_models, t, X, c);
      });
    } else {
      auto a = MakeOpransac(m);
      if (!a.ok()) throw RestockError(a.error());
      aligners.push_back(std::move(a).value());
      const Opransac* aligner = aligners.back().get();
      recognizers.push_back([&models, aligner](const SceneSegmentation& s, const std::string& t, const Pose& X,
                                               const PipelineConfig& c) {
        return RecognizeTarget(s, models, t, X, *aligner, c);
      });
    }
  }
  std::vector<std::string> labels;  // in the catalog's order, as the paper's tables
  for (const auto& p : catalog.value().products) labels.push_back(p.label);
  std::cout << "# restock bench recognition: set " << opt.set << ", scenes " << opt.seed << ".." << opt.seed + scenes - 1
            << " of " << scenario_file << ", " << std::thread::hardware_concurrency() << " hardware threads\n";
  // Every finished trial is appended to <out>/trials_<method>.jsonl at once: a crash or a kill
  // never loses a result that was already computed.
  std::vector<std::ofstream> logs;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    for (const auto& m : methods) logs.emplace_back(opt.out + "/trials_set" + std::to_string(opt.set) + "_" + m + ".jsonl");
  }
  std::ostringstream command;
  command << "restock bench recognition --set " << opt.set << " --scenes " << scenes << " --seed " << opt.seed
          << " --method " << opt.method << (opt.present_only ? " --present-only" : "") << (opt.scenario.empty() ? "" : " --scenario " + opt.scenario)
          << (opt.config.empty() ? "" : " --config " + opt.config);
  BenchStore store(opt.out, "bench-recognition", command.str());
  GlContext gl;
  // Calibrate the tray camera once, as an installer would, and use the estimate throughout.
  const SceneCalibration calibration =
      CalibrateScenarioCamera(LoadScenario(scenario_file, paths.assets_dir), 0, paths, gl);
  std::cout << "camera calibration (section 2.1): error " << std::fixed << std::setprecision(2)
            << calibration.trans_error_m * 1000 << " mm, " << calibration.rot_error_deg
            << " deg against the true pose\n";
  const Pose X_BC = calibration.X_BC;
  std::vector<MethodReport> reports(methods.size());
  for (size_t m = 0; m < methods.size(); ++m) reports[m].method = methods[m];
  for (int k = 0; k < scenes; ++k) {
    store.Start();
    std::vector<TrialRow> scene_trials;
    Scenario s = LoadScenario(scenario_file, paths.assets_dir);
    OverrideSeed(s, opt.seed + k);
    const SceneCapture capture = CaptureScene(std::move(s), paths, gl);
    const auto t_seg = Clock::now();
    const World& w = capture.backend->world();
    const PipelineConfig scene_config = PipelineConfigForWorld(config, w);
    auto scene = SegmentScene(capture.frame.image, X_BC, scene_config);
    const double seg_s = SecondsSince(t_seg);
    const auto truths = TrueProductPoses(w);
    const auto specs = TrueProductSpecs(w);
    std::vector<int> cluster_instance;
    if (scene.ok())
      for (const auto& c : scene.value().clusters) cluster_instance.push_back(ClusterInstance(c, truths, specs));
    auto label_of = [&](int cluster) {
      const int inst = cluster >= 0 && cluster < static_cast<int>(cluster_instance.size()) ? cluster_instance[cluster] : -1;
      return inst < 0 || truths[inst].set_id != opt.set ? std::string(kNoProduct) : truths[inst].label;
    };
    std::vector<std::string> targets;
    for (const auto& t : truths)
      if (t.role != "shelf" && t.set_id == opt.set && std::find(targets.begin(), targets.end(), t.label) == targets.end())
        targets.push_back(t.label);
    // Every known product not on the tray is asked for too: finding it is a false positive.
    std::vector<std::string> asked = targets;
    for (const auto& p : known.products)
      if (!opt.present_only && std::find(targets.begin(), targets.end(), p.label) == targets.end())
        asked.push_back(p.label);
    for (size_t m = 0; m < methods.size(); ++m) {
      for (const auto& target : asked) {
        Trial trial;
        trial.scene_seed = opt.seed + k;
        trial.target = target;
        trial.absent = std::find(targets.begin(), targets.end(), target) == targets.end();
        trial.chosen = kUnrecognized;
        const ProductSpec* spec = known.Find(target);
        trial.graspable = Graspable(*spec);
        if (scene.ok()) {
          auto rec = recognizers[m](scene.value(), target, X_BC, scene_config);
          if (!rec.ok()) throw RestockError(rec.error());
          const Recognition& r = rec.value();
          trial.fitness = r.fitness;
          trial.score = r.score;
          trial.recognized = r.recognized;
          trial.t_opransac = r.times.opransac;
          trial.t_icp = r.times.icp;
          trial.t_scene = seg_s + r.times.opransac + r.times.verify + r.times.icp;
          if (r.cluster >= 0) trial.chosen = label_of(r.cluster);
          for (size_t c = 0; c < r.per_cluster.size(); ++c) {
            const std::string l = label_of(static_cast<int>(c));
            trial.fitness_by_label[l] = std::max(trial.fitness_by_label[l], r.per_cluster[c].fitness);
            const ClusterAlignment& a = r.per_cluster[c];
            nlohmann::json jc = {{"label", l}, {"fitness", a.fitness}, {"score", a.score},
                                 {"visible_fitness", a.visible_fitness}, {"coverage", a.coverage}};
            // The pose this cluster would give, judged against the product it really is.
            if (l == target && a.score > 0) {
              Pose X = Pose::Identity();
              X.matrix() = a.X_CM.cast<double>();
              const PoseError e = ComputePoseError(*spec, truths[cluster_instance[c]].X_BO, X);
              jc["pose_error"] = {{"trans_mm", e.trans_m * 1000}, {"rot_deg", e.rot_deg}};
            }
            trial.clusters.push_back(jc);
          }
          trial.correct = r.recognized && trial.chosen == target;
          if (trial.correct && !trial.absent) {
            const int inst = cluster_instance[r.cluster];
            Pose X = Pose::Identity();
            X.matrix() = r.X_BO.cast<double>();
            trial.error = ComputePoseError(*spec, truths[inst].X_BO, X);
            trial.localized = Localized(*spec, *trial.error);
          }
        } else {
          trial.t_scene = seg_s;
        }
        if (trial.absent) trial.correct = !trial.recognized;  // right is finding nothing
        trial.graspable = trial.graspable && trial.recognized && !trial.absent;
        if (!logs.empty()) logs[m] << TrialJson(trial).dump() << std::endl;
        reports[m].trials.push_back(trial);
        scene_trials.push_back(StoreTrial(trial, methods[m]));
      }
    }
    store.Record(scenario_file, opt.seed + k, {{"set", std::to_string(opt.set)}, {"method", opt.method}}, scene_trials);
    std::cerr << "scene " << k + 1 << "/" << scenes << ": " << (scene.ok() ? scene.value().clusters.size() : 0)
              << " clusters, " << targets.size() << " targets\n";
  }
  nlohmann::json out;
  std::vector<nlohmann::json> js;
  for (const auto& r : reports) js.push_back(Report(r, labels, opt.set, scenes, opt.out));
  out = js.size() > 1 ? js[1] : js.back();  // fast, when compared with others
  if (js.size() > 2) {
    std::cout << "\n## all methods on the same scenes\n\n| method | success | chosen right (Table 2) | false positives | "
                 "unrecognized | localized (graspable) | absent found | whole scene median [s] |\n"
                 "|---|---|---|---|---|---|---|---|\n";
    for (const auto& j : js)
      std::cout << "| " << j["method"].get<std::string>() << " | " << Pct(j["success_rate"]) << "% | "
                << Pct(j["chosen_right_rate"]) << "% | "
                << Pct(j["false_positive_rate"]) << "% | " << Pct(j["unrecognized_rate"]) << "% | "
                << Pct(j["localized_rate"]) << "% | " << Pct(j["absent_false_positive_rate"]) << "% | "
                << std::setprecision(3) << j["time_s"]["scene"]["median"].get<double>() << " |\n";
    out["methods"] = js;
  }
  if (methods.size() >= 2 && methods[0] == "paper" && methods[1] == "fast") {
    const double paper = js[0]["time_s"]["opransac"]["median"], fast = js[1]["time_s"]["opransac"]["median"];
    const double ps = js[0]["time_s"]["scene"]["median"], fs = js[1]["time_s"]["scene"]["median"];
    std::cout << "\nspeed-up of fast over paper on the same scenes: OPRANSAC median x" << std::setprecision(1)
              << std::fixed << paper / std::max(fast, 1e-9) << ", whole scene median x" << ps / std::max(fs, 1e-9) << "\n";
    out["compared_with"] = js[0];
    out["speedup_opransac_median"] = paper / std::max(fast, 1e-9);
    out["speedup_scene_median"] = ps / std::max(fs, 1e-9);
  }
  out["calibration"] = {{"trans_error_mm", calibration.trans_error_m * 1000},
                        {"rot_error_deg", calibration.rot_error_deg}};
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace

void AddBenchRecognitionVerb(CLI::App* bench) {
  auto opt = std::make_shared<BenchOptions>();
  auto* rec = bench->add_subcommand("recognition", "Recognition and localization rates, confusion matrices and times "
                                                   "(paper, Tables 1-3, 8, 9)");
  rec->add_option("--set", opt->set, "Object set: 1 or 2")->required()->check(CLI::IsMember({1, 2}));
  rec->add_option("--scenes", opt->scenes, "Number of scenes (default: 50 for set 1, 20 for set 2)")->check(CLI::PositiveNumber);
  rec->add_option("--seed", opt->seed, "First scene seed; scenes use S .. S+N-1 (default 1)");
  AddThreadsOption(rec);
  rec->add_option("--method", opt->method, "paper | fast | vfh (global SoA baseline) | local (local SoA baseline) | "
                                           "both (paper and fast) | all (the four side by side; default fast)")
      ->check(CLI::IsMember({"paper", "fast", "vfh", "local", "both", "all"}));
  rec->add_option("--scenario", opt->scenario, "Scene template (default: scenes/bench_set<N>.yaml; the robustness "
                                                "cases of Tables 4-6: scenes/robust_{occlusion,distractor,all}.yaml)")
      ->check(CLI::ExistingFile);
  rec->add_option("--config", opt->config, "Pipeline parameters YAML")->check(CLI::ExistingFile);
  rec->add_flag("--present-only", opt->present_only, "Ask only for the products on the tray (the paper's protocol; "
                                                     "no absent-target trials)");
  rec->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  rec->add_option("--out", opt->out, "Folder for the confusion-matrix heatmaps (PNG), the trials (JSONL) and store.sqlite (the batch store's format, for restock regress and report)");
  rec->callback([opt] { RunBench(*opt); });
}

}  // namespace restock
