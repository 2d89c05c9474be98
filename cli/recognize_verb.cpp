// `restock recognize`: the hybrid pipeline on a simulated scene (or, later, a recorded cloud).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/verbs.h"
#include "core/io/pcd_io.h"
#include "core/perception/recognizer.h"
#include "sim/mujoco_backend.h"

namespace restock {
namespace {

struct RecognizeOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string target;
  std::string method = "paper";
  std::string config;
  std::string out;
};

nlohmann::json MatrixJson(const Eigen::Matrix4f& M) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(M(r, c));
  return v;
}

void RunRecognize(const RecognizeOptions& opt) {
  const PipelineConfig config = opt.config.empty() ? PipelineConfig{} : LoadPipelineConfig(opt.config);
  auto method = MakeOpransac(opt.method);
  if (!method.ok()) throw RestockError(method.error());
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadScenario(opt.scenario, paths.assets_dir);
  if (opt.seed) OverrideSeed(scenario, *opt.seed);
  auto world = World::Build(std::move(scenario), paths);
  world->Settle(0.5);
  GlContext gl;
  MujocoBackend backend(std::move(world), &gl);
  const CameraInfo& cam = backend.Info().cameras.at(0);
  auto frame = backend.CaptureDepth(cam.name);
  if (!frame.ok()) throw RestockError(frame.error());

  ModelLibrary models;
  for (const auto& p : backend.world().scenario().catalogs.front().products) {
    auto pc = ReadPcModel(p.pc_model_path);
    if (!pc.ok()) throw RestockError(pc.error());
    const Status s = models.Add(p.label, pc.value(), config);
    if (!s.ok()) throw RestockError(s.error());
  }
  StageTimes times;
  const auto t0 = std::chrono::steady_clock::now();
  auto scene = SegmentScene(frame.value().image, cam.X_BC_nominal, config, &times);
  if (!scene.ok()) throw RestockError(scene.error());
  auto rec = RecognizeTarget(scene.value(), models, opt.target, cam.X_BC_nominal, *method.value(), config);
  if (!rec.ok()) throw RestockError(rec.error());
  Recognition r = rec.value();
  times.opransac = r.times.opransac;
  times.icp = r.times.icp;
  times.verify = r.times.verify;
  times.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["target"] = r.target;
  j["method"] = opt.method;
  j["recognized"] = r.recognized;
  j["fitness"] = r.fitness;
  j["score"] = r.score;
  j["cluster"] = {{"index", r.cluster}, {"points", r.cluster_points}, {"count", scene.value().clusters.size()}};
  j["T_camera_object"] = MatrixJson(r.X_CO);
  j["T_base_object"] = MatrixJson(r.X_BO);
  j["time_s"] = {{"pass_through", times.pass_through}, {"plane", times.plane}, {"clusters", times.clusters},
                 {"describe_clusters", times.describe_clusters}, {"opransac", times.opransac}, {"verify", times.verify},
                 {"icp", times.icp}, {"total", times.total}};
  std::vector<double> row;
  for (const auto& a : r.per_cluster) row.push_back(a.fitness);
  j["fitness_per_cluster"] = row;
  j["icp_iterations"] = r.icp_iterations;
  std::filesystem::create_directories(opt.out);
  std::ofstream(std::filesystem::path(opt.out) / "result.json") << j.dump(2) << "\n";
  std::cout << j.dump(2) << "\n";
}

}  // namespace

void AddRecognizeVerb(CLI::App& app) {
  auto opt = std::make_shared<RecognizeOptions>();
  opt->scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand("recognize", "Recognize and 6D-localize a target product with the hybrid pipeline");
  verb->add_option("--scenario", opt->scenario, "Scenario YAML file (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--seed", opt->seed, "Override the scenario's seed");
  verb->add_option("--target", opt->target, "Label of the product to find")->required();
  verb->add_option("--method", opt->method, "OPRANSAC implementation: paper | fast (default: paper)");
  verb->add_option("--config", opt->config, "Pipeline parameters YAML (default: built-in, docs/perception.md)")
      ->check(CLI::ExistingFile);
  verb->add_option("--out", opt->out, "Folder to write result.json and pictures into")->required();
  verb->callback([opt] { RunRecognize(*opt); });
}

}  // namespace restock
