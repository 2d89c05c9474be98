// `restock bench reactive`: the proximity layer (paper, section 3.4) on and off on the same
// placements beside stock the map does not contain (sim/trials/reactive_trials.h): how often the gripper
// or the product touches the stock or the shelf, how close it comes, and where the product ends up.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/result_json.h"
#include "cli/bench_context.h"
#include "cli/bench_store.h"
#include "cli/verbs.h"
#include "core/common/statistics.h"
#include "core/viz/charts.h"
#include "core/viz/execution_plots.h"
#include "sim/scenario/repository_root.h"
#include "sim/trials/reactive_trials.h"
#include "sim/world/world.h"

namespace restock {
namespace {

struct ReactiveBenchOptions {
  int trials = 50;
  uint64_t seed = 1;
  std::string scenario;
  std::string json;
  std::string out;
};

struct ReactiveRun {
  uint64_t seed = 0;
  bool reactive = false;
  double gap_m = 0, slant_deg = 0;
  ReactiveTrialResult result;
  double wall_s = 0;
};

nlohmann::json RunJson(const ReactiveRun& r) {
  const ReactiveTrialResult& g = r.result;
  return {{"seed", r.seed}, {"reactive", r.reactive}, {"gap_mm", r.gap_m * 1000}, {"slant_deg", r.slant_deg},
          {"stop", ToString(g.execution.stop)}, {"collided", g.collided}, {"first_contact", g.first_contact},
          {"peak_contact_n", g.peak_contact_n}, {"min_distance_mm", g.min_distance_m ? nlohmann::json(*g.min_distance_m * 1000) : nlohmann::json()},
          {"placement_error_mm", g.placement_error_m * 1000}};
}

// A run as the batch store keeps it: grouped by the reactive layer on or off; success is a place
// completed without touching the stock.
TrialRow StoreTrial(const ReactiveRun& r) {
  const ReactiveTrialResult& g = r.result;
  TrialRow row;
  row.controller = r.reactive ? "reactive" : "no-reactive";
  row.success = !g.collided && g.execution.stop == ExecutionStop::kCompleted;
  row.cause = row.success ? "" : g.collided ? "collision" : ToString(g.execution.stop);
  row.wall_s = r.wall_s;
  // An unmeasured distance (NaN) is left out of the metrics.
  row.metrics = MetricsText({{"min_distance_mm", 1000 * g.min_distance_m.value_or(std::nan(""))},
                             {"peak_contact_n", g.peak_contact_n},
                             {"placement_error_mm", 1000 * g.placement_error_m}});
  return row;
}

void RunReactiveBench(ReactiveBenchOptions opt) {
  if (opt.trials < 1) ThrowInvalid("--trials must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_reactive.yaml";
  std::ofstream log;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    log.open(opt.out + "/runs.jsonl");  // every run as it finishes
  }
  std::ostringstream command;
  command << "restock bench reactive --trials " << opt.trials << " --seed " << opt.seed;
  std::cout << "# " << command.str() << "\n# " << MachineLine() << "; scene " << opt.scenario << "\n";
  BenchStore store(opt.out, "bench-reactive", command.str());
  std::vector<ReactiveRun> runs;
  std::vector<uint64_t> skipped;
  int done = 0;
  uint64_t seed = opt.seed;
  for (; done < opt.trials && seed < opt.seed + 3 * static_cast<uint64_t>(opt.trials); ++seed) {
    store.Start();
    ReactiveTrialOptions to;
    to.scenario = opt.scenario;
    to.seed = seed;
    auto trial = PlanReactiveTrial(to);
    if (!trial.ok()) {
      skipped.push_back(seed);
      std::cerr << "seed " << seed << ": no plan (" << trial.error().message.substr(0, 120) << "...), skipped\n";
      continue;
    }
    for (bool reactive : {false, true}) {
      ReactiveRun r;
      r.seed = seed;
      r.reactive = reactive;
      r.gap_m = trial.value().gap_m;
      r.slant_deg = trial.value().slant_deg;
      const auto t_run = std::chrono::steady_clock::now();
      r.result = RunReactiveTrial(trial.value(), reactive);
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
      if (log.is_open()) log << RunJson(r).dump() << std::endl;
      runs.push_back(std::move(r));
    }
    store.Record(opt.scenario, seed, {}, {StoreTrial(runs[runs.size() - 2]), StoreTrial(runs.back())});
    std::cerr << "trial " << ++done << "/" << opt.trials << " (seed " << seed << ") done\n";
  }
  nlohmann::json out;
  out["command"] = command.str();
  out["machine"] = MachineLine();
  out["seeds"] = {opt.seed, seed - 1};
  out["seeds_skipped"] = skipped;
  out["trials"] = done;
  std::cout << "\n" << done << " trials, seeds " << opt.seed << ".." << seed - 1 << " (" << skipped.size()
            << " skipped: no plan); contact threshold " << kReactiveContactThresholdN << " N\n\n"
            << "| reactive layer | collision rate | completed | grasp lost | min distance median [mm] | "
               "placement error median [mm] |\n|---|---|---|---|---|---|\n";
  for (bool reactive : {false, true}) {
    std::vector<double> dist, err;
    int n = 0, hits = 0, completed = 0, lost = 0;
    for (const ReactiveRun& r : runs) {
      if (r.reactive != reactive) continue;
      ++n;
      hits += r.result.collided;
      completed += r.result.execution.stop == ExecutionStop::kCompleted;
      lost += r.result.execution.stop == ExecutionStop::kGraspLost;
      if (r.result.min_distance_m) dist.push_back(*r.result.min_distance_m * 1000);  // measured runs only
      err.push_back(r.result.placement_error_m * 1000);
    }
    const Summary d = Summarize(dist), e = Summarize(err);
    const double rate = n ? double(hits) / n : 0;
    std::cout << std::fixed << std::setprecision(1) << "| " << (reactive ? "on" : "off") << " | " << 100 * rate << "% ("
              << hits << "/" << n << ") | " << completed << "/" << n << " | " << lost << "/" << n << " | " << d.median
              << " | " << e.median << " |\n";
    out[reactive ? "with_reactive" : "without_reactive"] = {
        {"collision_rate", rate}, {"min_distance_mm_median", d.median}, {"placement_error_mm_median", e.median},
        {"completed", completed}, {"grasp_lost", lost}, {"runs", n}};
  }
  if (!opt.out.empty())
    for (const ReactiveRun& r : runs) {
      if (!r.reactive) continue;
      const ReactiveMotionConfig config;
      for (const auto& [image, name] : {std::pair{ProximityPlot(r.result.execution, config, 3), "distances.png"},
                                        std::pair{TrackingPlot(r.result.execution, 3), "joints.png"}}) {
        const Status st = WritePng(image, opt.out + "/" + name);
        if (!st.ok()) throw RestockError(st.error());
      }
      break;
    }
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace

void AddBenchReactiveVerb(CLI::App* bench) {
  auto opt = std::make_shared<ReactiveBenchOptions>();
  auto* verb = bench->add_subcommand("reactive", "The proximity layer on and off on placements beside stock the map "
                                                 "misses (section 3.4, Figures 22-23)");
  verb->add_option("--trials", opt->trials, "Trials (default 50)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First trial seed (default 1); seeds without a plan are skipped");
  AddThreadsOption(verb);
  verb->add_option("--scenario", opt->scenario, "Trial scene (default: scenes/bench_reactive.yaml)")
      ->check(CLI::ExistingFile);
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, distances.png and joints.png");
  verb->callback([opt] { RunReactiveBench(*opt); });
}

}  // namespace restock
