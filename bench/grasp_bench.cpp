#include "bench/grasp_bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/result_json.h"
#include "bench/common/bench_output.h"
#include "bench/common/bench_store.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "core/common/number_text.h"
#include "core/common/statistics.h"
#include "core/control/grasp_force_controller.h"
#include "core/viz/charts.h"
#include "core/viz/execution_plots.h"
#include "sim/scenario/repository_root.h"
#include "sim/trials/grasp_trials.h"

namespace restock {
namespace {

const char* const kControllers[] = {"slipping", "static", "constant_min", "constant_max"};
constexpr int kControllerCount = 4;
constexpr double kGripperMaxForceN = 40.0;  // MujocoBackend's finger drive limit
constexpr double kFirmTurnDeg = 5.0;  // ours: the maximum force held the product firmly if it turned less

// One controller on one trial, as the table and runs.jsonl see it.
struct GraspRun {
  std::string product, controller;
  uint64_t seed = 0;
  // The gripper's maximum force held the product through the whole trial, turning it less than
  // kFirmTurnDeg; otherwise the grasp is beyond any grasp-force control and the trial is reported
  // apart.
  bool holdable = true;
  GraspTrialResult result;
  double static_min_n = 0;  // the trial's, from the constant_max run
  double static_need_n = 0; // the weight's mean need through that run's carry and hold
  double floor_slip_mm = 0; // constant_max's slip on the trial: the simulator's creep floor
  double wall_s = 0;        // the run's wall time
};

nlohmann::json RunJson(const GraspRun& r) {
  const GraspTrialResult& g = r.result;
  return {{"product", r.product}, {"controller", r.controller}, {"seed", r.seed}, {"holdable", r.holdable},
          {"dropped", g.dropped}, {"stop", ToString(g.execution.stop)}, {"slip_mm", g.slip_mm},
          {"slip_deg", g.slip_deg}, {"carry_slip_mm", g.carry_slip_mm}, {"carry_slip_deg", g.carry_slip_deg},
          {"grip_mean_n", g.grip_mean_n}, {"grip_peak_n", g.grip_peak_n}, {"static_min_n", r.static_min_n},
          {"static_need_mean_n", r.static_need_n},
          {"slip_over_floor_mm", std::max(0.0, g.slip_mm - r.floor_slip_mm)},
          {"weight_n", g.weight_n}};
}

// A run as the batch store keeps it: grouped by product and controller; success is carrying the
// product through the trial without a drop.
TrialRow StoreTrial(const GraspRun& r) {
  const GraspTrialResult& g = r.result;
  TrialRow row;
  row.target = r.product;
  row.controller = r.controller;
  row.success = !g.dropped && g.execution.stop == ExecutionStop::kCompleted;
  row.cause = row.success ? "" : g.dropped ? "dropped" : ToString(g.execution.stop);
  row.wall_s = r.wall_s;
  row.metrics = MetricsText({{"slip_mm", g.slip_mm}, {"slip_deg", g.slip_deg}, {"grip_mean_n", g.grip_mean_n},
                             {"holdable", r.holdable}});
  return row;
}

// Slip of every controller on the same trial, over time.
Image SlipPlot(const std::vector<const GraspRun*>& runs, const std::string& title) {
  const std::array<Rgb, 4> colours = {Rgb{30, 90, 220}, Rgb{20, 160, 80}, Rgb{220, 50, 40}, Rgb{120, 120, 120}};
  std::vector<Series> series;
  for (size_t k = 0; k < runs.size(); ++k) {
    Series s{runs[k]->controller, {}, {}, colours[k % colours.size()]};
    const auto& log = runs[k]->result.execution.log;
    for (size_t i = 0; i < log.size() && i < runs[k]->result.slip_trace_mm.size(); ++i) {
      s.x.push_back(log[i].t_s);
      s.y.push_back(std::min(runs[k]->result.slip_trace_mm[i], 25.0));
    }
    series.push_back(s);
  }
  return LineChart(series, title, "time [s]", "slip at the contact [mm] (clipped at 25)");
}

std::string GraspCommand(const GraspBenchOptions& opt) {
  std::ostringstream command;
  command << "restock bench grasp --products " << CommaList(opt.products) << " --trials " << opt.trials << " --seed "
          << opt.seed << " --pulses " << opt.pulses;
  return command.str();
}

// The four controllers on one planned trial; each run then knows what the gripper's maximum did there.
std::vector<GraspRun> RunControllers(const GraspTrialPlan& trial, const std::string& product, uint64_t seed) {
  std::vector<GraspRun> runs;
  for (const char* name : kControllers) {
    const GraspForceConfig cfg =
        NamedGraspController(name, trial.product_mass_kg, trial.product_mu, kGripperMaxForceN).value();
    GraspRun r;
    r.product = product;
    r.controller = name;
    r.seed = seed;
    const auto t_run = std::chrono::steady_clock::now();
    r.result = RunGraspTrial(trial, cfg);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    runs.push_back(std::move(r));
  }
  const GraspTrialResult max_run = runs.back().result;
  for (GraspRun& r : runs) {
    r.holdable = max_run.execution.stop == ExecutionStop::kCompleted && !max_run.dropped && max_run.slip_deg < kFirmTurnDeg;
    r.static_min_n = max_run.static_min_n;
    r.static_need_n = max_run.static_need_mean_n;
    r.floor_slip_mm = max_run.slip_mm;
  }
  return runs;
}

// One controller's row over every trial: drops as the task's judge counts them, slips and grips
// over the holdable trials it completed; its JSON entry goes to `out`.
std::vector<std::string> ControllerRow(const char* name, const std::vector<GraspRun>& runs, int trials,
                                       nlohmann::json& out) {
  std::vector<double> mm, deg, ratio, need_ratio, over;
  double grip_sum = 0, grip_peak = 0;
  int n = 0, drops = 0, drops_all = 0, completed = 0;
  for (const GraspRun& r : runs) {
    if (r.controller != name) continue;
    drops_all += r.result.dropped;
    if (!r.holdable) continue;
    ++n;
    drops += r.result.dropped;
    if (r.result.execution.stop != ExecutionStop::kCompleted) continue;
    ++completed;
    mm.push_back(r.result.slip_mm);
    over.push_back(std::max(0.0, r.result.slip_mm - r.floor_slip_mm));
    deg.push_back(r.result.slip_deg);
    grip_sum += r.result.grip_mean_n;
    grip_peak = std::max(grip_peak, r.result.grip_peak_n);
    if (r.static_min_n > 0) ratio.push_back(r.result.grip_mean_n / r.static_min_n);
    if (r.static_need_n > 0) need_ratio.push_back(r.result.grip_mean_n / r.static_need_n);
  }
  const Summary m = Summarize(mm), d = Summarize(deg), q = Summarize(ratio), f = Summarize(over), nq = Summarize(need_ratio);
  const double rate = n ? double(drops) / n : 0, grip_mean = completed ? grip_sum / completed : 0;
  out["controllers"][name] = {{"drop_rate", rate}, {"drops_all_trials", drops_all}, {"trials", n}, {"completed", completed},
                              {"slip_mm_median", m.median}, {"slip_mm_max", m.max}, {"slip_over_floor_mm_max", f.max},
                              {"slip_deg_median", d.median}, {"slip_deg_max", d.max}, {"grip_mean_n", grip_mean},
                              {"grip_peak_n", grip_peak}, {"grip_over_static_min_mean", q.mean},
                              {"grip_over_static_min_max", q.max}, {"grip_over_static_need_mean", nq.mean}};
  return {name, std::to_string(completed) + "/" + std::to_string(n), Percent(rate),
          std::to_string(drops_all) + "/" + std::to_string(trials), Fixed(m.median, 2), Fixed(m.max, 2),
          Fixed(f.max, 2), Fixed(d.median, 2), Fixed(d.max, 2), Fixed(grip_mean, 1), Fixed(grip_peak, 1),
          Fixed(q.mean, 2), Fixed(nq.mean, 2)};
}

// The table of every controller, its JSON entries in `out`.
void PrintGraspTable(const std::vector<GraspRun>& runs, nlohmann::json& out) {
  int trials = 0, holdable = 0;
  for (const GraspRun& r : runs)
    if (r.controller == std::string("slipping")) ++trials, holdable += r.holdable;
  out["trials"] = trials;
  out["trials_holdable"] = holdable;
  std::cout << "\n" << trials << " trials (" << holdable << " holdable: 40 N carried the product through, turning it "
            << "less than " << kFirmTurnDeg << " deg; the rest are beyond any grasp force and left out of the table)\n\n";
  std::cout << "Drops as the task's judge counts them (the grasp lost, or never made); slips and grips over the "
               "holdable trials each controller completed (a run stopped early has a shortened slip)\n\n";
  MarkdownTable table{{"controller", "completed", "drop rate", "drops, all trials", "slip median [mm]", "slip max [mm]",
                       "over floor max [mm]", "slip median [deg]", "slip max [deg]", "grip mean [N]", "grip peak [N]",
                       "grip / static minimum (hold)", "grip / weight's need (carry, hold)"},
                      {}};
  for (const char* name : kControllers) table.rows.push_back(ControllerRow(name, runs, trials, out));
  PrintTable(std::cout, table);
}

// The first holdable trial's pictures: forces of slipping control (lift, then the pulses), and
// every controller's slip.
void WriteGraspPictures(const std::vector<GraspRun>& runs, const std::string& dir) {
  for (size_t i = 0; i + kControllerCount <= runs.size(); i += kControllerCount) {
    if (!runs[i].holdable) continue;
    const std::string tag = runs[i].product + ", seed " + std::to_string(runs[i].seed);
    const ExecutionResult& slipping = runs[i].result.execution;
    ThrowIfError(WritePng(GraspForcePlot(slipping, "slipping control, lift and carry (Figure 21): " + tag, 2, 2),
                          dir + "/lift_forces.png"));
    ThrowIfError(WritePng(GraspForcePlot(slipping, "slipping control under force/torque pulses (Figure 20): " + tag, 3, 3),
                          dir + "/disturbance_forces.png"));
    std::vector<const GraspRun*> same;
    for (int k = 0; k < kControllerCount; ++k) same.push_back(&runs[i + k]);
    ThrowIfError(WritePng(SlipPlot(same, "slip of the four controllers on one trial: " + tag), dir + "/slip.png"));
    return;
  }
}

}  // namespace

void RunGraspBench(GraspBenchOptions opt) {
  if (opt.trials < 1) ThrowInvalid("--trials must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_grasp.yaml";
  const std::string command = GraspCommand(opt);
  PrintBenchHeader(std::cout, command, "scene " + opt.scenario);
  JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
  BenchStore store(opt.out, "bench-grasp", command);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<GraspRun> runs;
  nlohmann::json skipped = nlohmann::json::object();
  uint64_t last_seed = opt.seed;
  int rejected_draws = 0;  // tray draws the reach check rejected (sim/task/scene_draw.h)
  for (const std::string& product : opt.products) {
    int done = 0;
    // Seeds whose placement leaves no feasible task are skipped and replaced (up to 5 N seeds).
    for (uint64_t seed = opt.seed; done < opt.trials && seed < opt.seed + 5 * static_cast<uint64_t>(opt.trials); ++seed) {
      GraspTrialOptions to;
      to.scenario = opt.scenario;
      to.product = product;
      to.seed = seed;
      to.pulses = opt.pulses;
      auto trial = PlanGraspTrial(to);
      if (!trial.ok()) {
        skipped[product].push_back(seed);
        std::cerr << product << " seed " << seed << ": no feasible task (" << trial.error().message.substr(0, 120)
                  << "...), skipped\n";
        continue;
      }
      last_seed = std::max(last_seed, seed);
      rejected_draws += trial.value().rejected_draws;
      store.Start();
      std::vector<GraspRun> trial_runs = RunControllers(trial.value(), product, seed);
      std::vector<TrialRow> rows;
      for (const GraspRun& r : trial_runs) log.Append(RunJson(r)), rows.push_back(StoreTrial(r));
      store.Record(opt.scenario, seed, {{"product", product}, {"pulses", std::to_string(opt.pulses)}}, rows);
      std::cerr << product << " trial " << done + 1 << "/" << opt.trials << " (seed " << seed << ")"
                << (trial_runs.front().holdable ? "" : ": beyond the gripper (40 N did not hold it firmly: " +
                                                          std::string(ToString(trial_runs.back().result.execution.stop)) + ")")
                << "\n";
      for (GraspRun& r : trial_runs) runs.push_back(std::move(r));
      ++done;
    }
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json out = BenchSummary(command);
  out["seeds"] = {opt.seed, last_seed};
  out["seeds_skipped"] = skipped;
  out["rejected_draws"] = rejected_draws;
  PrintGraspTable(runs, out);
  std::cout << "\n" << runs.size() << " runs in " << Fixed(total_s, 0) << " s; tray draws rejected by the reach check: "
            << rejected_draws << "\n";
  if (!opt.out.empty()) WriteGraspPictures(runs, opt.out);
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
