// `restock bench grasp`: the reactive grasp controller (paper, section 4) against its baselines on
// the same trials. Each trial grasps one product along a task planned from its true pose, lifts and
// carries it along the planned path, then holds it under seeded force and torque pulses
// (sim/trials/grasp_trials.h). Four controllers run every trial: slipping control (static + dynamic),
// the static part alone, a constant weight / (2 mu) and the gripper's maximum.
#include <algorithm>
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
#include "sim/trials/grasp_trials.h"
#include "sim/world/world.h"

namespace restock {
namespace {

const char* const kControllers[] = {"slipping", "static", "constant_min", "constant_max"};
constexpr int kControllerCount = 4;
constexpr double kGripperMaxForceN = 40.0;  // MujocoBackend's finger drive limit
constexpr double kFirmTurnDeg = 5.0;  // ours: the maximum force held the product firmly if it turned less

struct GraspBenchOptions {
  std::vector<std::string> products{"E", "F", "I", "K"};
  int trials = 10;
  uint64_t seed = 1;
  int pulses = 3;
  std::string scenario;
  std::string json;
  std::string out;
};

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

void RunGraspBench(GraspBenchOptions opt) {
  if (opt.trials < 1) ThrowInvalid("--trials must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_grasp.yaml";
  std::ofstream log;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    log.open(opt.out + "/runs.jsonl");  // every run as it finishes: a kill loses nothing done
  }
  std::ostringstream command;
  command << "restock bench grasp --products ";
  for (size_t i = 0; i < opt.products.size(); ++i) command << (i ? "," : "") << opt.products[i];
  command << " --trials " << opt.trials << " --seed " << opt.seed << " --pulses " << opt.pulses;
  std::cout << "# " << command.str() << "\n# " << MachineLine() << "; scene " << opt.scenario << "\n";
  BenchStore store(opt.out, "bench-grasp", command.str());
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<GraspRun> runs;
  nlohmann::json skipped = nlohmann::json::object();
  uint64_t last_seed = opt.seed;
  for (const std::string& product : opt.products) {
    int done = 0;
    // Seeds whose placement leaves no feasible task are skipped and replaced (up to 5 N seeds).
    for (uint64_t seed = opt.seed; done < opt.trials && seed < opt.seed + 5 * static_cast<uint64_t>(opt.trials);
         ++seed) {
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
      store.Start();
      std::vector<GraspRun> trial_runs;
      for (const char* name : kControllers) {
        const GraspForceConfig cfg =
            NamedGraspController(name, trial.value().product_mass_kg, trial.value().product_mu, kGripperMaxForceN).value();
        GraspRun r;
        r.product = product;
        r.controller = name;
        r.seed = seed;
        const auto t_run = std::chrono::steady_clock::now();
        r.result = RunGraspTrial(trial.value(), cfg);
        r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
        trial_runs.push_back(std::move(r));
      }
      const GraspRun& max_run = trial_runs.back();
      for (GraspRun& r : trial_runs) {
        r.holdable = max_run.result.execution.stop == ExecutionStop::kCompleted && !max_run.result.dropped &&
                     max_run.result.slip_deg < kFirmTurnDeg;
        r.static_min_n = max_run.result.static_min_n;
        r.static_need_n = max_run.result.static_need_mean_n;
        r.floor_slip_mm = max_run.result.slip_mm;
        if (log.is_open()) log << RunJson(r).dump() << std::endl;
      }
      std::vector<TrialRow> rows;
      for (const GraspRun& r : trial_runs) rows.push_back(StoreTrial(r));
      store.Record(opt.scenario, seed, {{"product", product}, {"pulses", std::to_string(opt.pulses)}}, rows);
      std::cerr << product << " trial " << done + 1 << "/" << opt.trials << " (seed " << seed << ")"
                << (trial_runs.front().holdable ? "" : ": beyond the gripper (40 N did not hold it firmly: " +
                                                          std::string(ToString(max_run.result.execution.stop)) + ")")
                << "\n";
      for (GraspRun& r : trial_runs) runs.push_back(std::move(r));
      ++done;
    }
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json out;
  out["command"] = command.str();
  out["machine"] = MachineLine();
  out["seeds"] = {opt.seed, last_seed};
  out["seeds_skipped"] = skipped;
  int trials = 0, holdable = 0;
  for (const GraspRun& r : runs)
    if (r.controller == std::string("slipping")) ++trials, holdable += r.holdable;
  out["trials"] = trials;
  out["trials_holdable"] = holdable;
  std::cout << "\n" << trials << " trials (" << holdable << " holdable: 40 N carried the product through, turning it "
            << "less than " << kFirmTurnDeg << " deg; the rest are beyond any grasp force and left out of the table)\n\n";
  std::cout << "Drops as the task's judge counts them (the grasp lost, or never made); slips and grips over the "
               "holdable trials each controller completed (a run stopped early has a shortened slip)\n\n";
  std::cout << "| controller | completed | drop rate | drops, all trials | slip median [mm] | slip max [mm] | over floor max [mm] | "
               "slip median [deg] | slip max [deg] | grip mean [N] | grip peak [N] | grip / static minimum (hold) | grip / weight's need (carry, hold) |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const char* name : kControllers) {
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
    const Summary m = Summarize(mm), d = Summarize(deg), q = Summarize(ratio), f = Summarize(over),
                  nq = Summarize(need_ratio);
    const double rate = n ? double(drops) / n : 0, grip_mean = completed ? grip_sum / completed : 0;
    std::cout << std::fixed << "| " << name << " | " << completed << "/" << n << " | " << std::setprecision(1) << 100 * rate << "% | " << drops_all << "/"
              << trials << " | " << std::setprecision(2) << m.median << " | " << m.max << " | " << f.max << " | " << d.median << " | "
              << d.max << " | " << std::setprecision(1) << grip_mean << " | " << grip_peak << " | "
              << std::setprecision(2) << q.mean << " | " << nq.mean << " |\n";
    out["controllers"][name] = {{"drop_rate", rate}, {"drops_all_trials", drops_all}, {"trials", n}, {"completed", completed},
                                {"slip_mm_median", m.median}, {"slip_mm_max", m.max}, {"slip_over_floor_mm_max", f.max},
                                {"slip_deg_median", d.median},
                                {"slip_deg_max", d.max}, {"grip_mean_n", grip_mean}, {"grip_peak_n", grip_peak},
                                {"grip_over_static_min_mean", q.mean}, {"grip_over_static_min_max", q.max},
                                {"grip_over_static_need_mean", nq.mean}};
  }
  std::cout << "\n" << runs.size() << " runs in " << std::setprecision(0) << total_s << " s\n";

  if (!opt.out.empty()) {
    // The first holdable trial's pictures: forces of slipping control (lift, then the pulses), and
    // every controller's slip.
    for (size_t i = 0; i + kControllerCount <= runs.size(); i += kControllerCount) {
      if (!runs[i].holdable) continue;
      const std::string tag = runs[i].product + ", seed " + std::to_string(runs[i].seed);
      ThrowIfError(WritePng(GraspForcePlot(runs[i].result.execution, "slipping control, lift and carry (Figure 21): " + tag, 2, 2),
                     opt.out + "/lift_forces.png"));
      ThrowIfError(WritePng(GraspForcePlot(runs[i].result.execution, "slipping control under force/torque pulses (Figure 20): " + tag, 3, 3),
                     opt.out + "/disturbance_forces.png"));
      std::vector<const GraspRun*> same;
      for (int k = 0; k < kControllerCount; ++k) same.push_back(&runs[i + k]);
      ThrowIfError(WritePng(SlipPlot(same, "slip of the four controllers on one trial: " + tag), opt.out + "/slip.png"));
      break;
    }
  }
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace

void AddBenchGraspVerb(CLI::App* bench) {
  auto opt = std::make_shared<GraspBenchOptions>();
  auto* verb = bench->add_subcommand("grasp", "Slipping control against static, constant-minimum and maximum grasp "
                                              "forces on the same lift, carry and disturbance trials (section 4)");
  verb->add_option("--products", opt->products, "Products to grasp (default E,F,I,K, the paper's)")->delimiter(',');
  verb->add_option("--trials", opt->trials, "Trials per product (default 10)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First trial seed (default 1); seeds without a feasible task are skipped");
  AddThreadsOption(verb);
  verb->add_option("--pulses", opt->pulses, "Disturbance pulses per trial (default 3)")->check(CLI::NonNegativeNumber);
  verb->add_option("--scenario", opt->scenario, "Trial scene (default: scenes/bench_grasp.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, lift_forces.png, disturbance_forces.png, slip.png");
  verb->callback([opt] { RunGraspBench(*opt); });
}

}  // namespace restock
