#include "bench/reactive_bench.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "batch/result_json.h"
#include "bench/common/bench_output.h"
#include "bench/common/bench_store.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "core/common/statistics.h"
#include "core/viz/execution_plots.h"
#include "sim/scenario/repository_root.h"
#include "sim/trials/reactive_trials.h"

namespace restock {
namespace {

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
          {"first_contact_s", g.first_contact_s ? nlohmann::json(*g.first_contact_s) : nlohmann::json()},
          {"stock_seen_s", g.stock_seen_s ? nlohmann::json(*g.stock_seen_s) : nlohmann::json()},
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

// One trial with the layer off, then on.
std::vector<ReactiveRun> RunBothWays(const ReactiveTrialPlan& trial, uint64_t seed) {
  std::vector<ReactiveRun> runs;
  for (bool reactive : {false, true}) {
    ReactiveRun r;
    r.seed = seed;
    r.reactive = reactive;
    r.gap_m = trial.gap_m;
    r.slant_deg = trial.slant_deg;
    const auto t_run = std::chrono::steady_clock::now();
    r.result = RunReactiveTrial(trial, reactive);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    runs.push_back(std::move(r));
  }
  return runs;
}

// The layer off or on over every trial: the table's row, its JSON entry in `out`.
std::vector<std::string> LayerRow(bool reactive, const std::vector<ReactiveRun>& runs, nlohmann::json& out) {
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
  out[reactive ? "with_reactive" : "without_reactive"] = {
      {"collision_rate", rate}, {"min_distance_mm_median", d.median}, {"placement_error_mm_median", e.median},
      {"completed", completed}, {"grasp_lost", lost}, {"runs", n}};
  const std::string of_n = "/" + std::to_string(n);
  return {reactive ? "on" : "off", Percent(rate) + " (" + std::to_string(hits) + of_n + ")",
          std::to_string(completed) + of_n, std::to_string(lost) + of_n, Fixed(d.median, 1), Fixed(e.median, 1)};
}

// The first reactive run's distances and joints.
void WriteReactivePictures(const std::vector<ReactiveRun>& runs, const std::string& dir) {
  for (const ReactiveRun& r : runs) {
    if (!r.reactive) continue;
    ThrowIfError(WritePng(ProximityPlot(r.result.execution, ReactiveMotionConfig{}, 3), dir + "/distances.png"));
    ThrowIfError(WritePng(TrackingPlot(r.result.execution, 3), dir + "/joints.png"));
    return;
  }
}

}  // namespace

void RunReactiveBench(ReactiveBenchOptions opt) {
  if (opt.trials < 1) ThrowInvalid("--trials must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_reactive.yaml";
  const std::string command =
      "restock bench reactive --trials " + std::to_string(opt.trials) + " --seed " + std::to_string(opt.seed);
  PrintBenchHeader(std::cout, command, "scene " + opt.scenario);
  JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
  BenchStore store(opt.out, "bench-reactive", command);
  std::vector<ReactiveRun> runs;
  std::vector<uint64_t> skipped, blind_seeds;
  int blind_collided = 0;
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
    const std::vector<ReactiveRun> both = RunBothWays(trial.value(), seed);
    const bool blind = !StockSeenBeforeTouched(both[0].result);
    for (const ReactiveRun& r : both) {
      nlohmann::json line = RunJson(r);
      line["blind"] = blind;
      log.Append(line);
    }
    if (blind) {
      blind_seeds.push_back(seed);
      blind_collided += both[1].result.collided;
      std::cerr << "seed " << seed << ": blind draw (touched before any sensor saw the stock), redrawn\n";
      continue;
    }
    for (const ReactiveRun& r : both) runs.push_back(r);
    store.Record(opt.scenario, seed, {}, {StoreTrial(both[0]), StoreTrial(both[1])});
    std::cerr << "trial " << ++done << "/" << opt.trials << " (seed " << seed << ") done\n";
  }
  nlohmann::json out = BenchSummary(command);
  out["seeds"] = {opt.seed, seed - 1};
  out["seeds_skipped"] = skipped;
  out["trials"] = done;
  out["blind_seeds"] = blind_seeds;
  out["blind_collided_with_layer"] = blind_collided;
  std::cout << "\n" << done << " trials, seeds " << opt.seed << ".." << seed - 1 << " (" << skipped.size()
            << " skipped: no plan); contact threshold " << kReactiveContactThresholdN << " N\n"
            << blind_seeds.size() << " blind draws redrawn (the stock touched before any sensor had it within d_m; "
            << blind_collided << " of them collided with the layer on too)\n\n";
  MarkdownTable table{{"reactive layer", "collision rate", "completed", "grasp lost", "min distance median [mm]",
                       "placement error median [mm]"},
                      {}};
  for (bool reactive : {false, true}) table.rows.push_back(LayerRow(reactive, runs, out));
  PrintTable(std::cout, table);
  if (!opt.out.empty()) WriteReactivePictures(runs, opt.out);
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
