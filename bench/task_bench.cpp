#include "bench/task_bench.h"

#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "batch/batch_commands.h"
#include "batch/comparison_statistics.h"
#include "batch/result_json.h"
#include "batch/result_store.h"
#include "batch/verb_results.h"
#include "bench/common/bench_output.h"
#include "bench/common/bench_store.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "core/common/number_text.h"
#include "core/common/statistics.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/task_records.h"
#include "sim/task/task_run.h"

namespace restock {
namespace {

// Every cause in the order of Table 10's columns, success first.
const std::vector<FailureCause> kCauses = {
    FailureCause::kNone,      FailureCause::kNotRecognized, FailureCause::kNotLocalized, FailureCause::kNoGrasp,
    FailureCause::kNoPlan,    FailureCause::kCollision,     FailureCause::kSlipped,      FailureCause::kDropped,
    FailureCause::kMisplaced, FailureCause::kTimeout,       FailureCause::kLinkLost,  FailureCause::kNotTried};

// What the table counts, target by target, over the scenes.
struct TaskCounts {
  std::map<std::string, std::map<std::string, int>> causes;  // label -> cause -> targets
  std::map<std::string, int> owed, beyond_reach;  // owed: every scene's target, tried or not
  std::map<std::string, std::vector<double>> cycle_s, execute_sim_s;  // of each placement
  std::vector<double> turn_wall_s;
  std::vector<std::string> failed_jobs;  // scenes whose job ended without a result
  int rejected_draws = 0;  // tray draws the reach check rejected, over every scene
};

std::string TaskCommand(const TaskBenchOptions& opt) {
  std::ostringstream command;
  command << "restock bench task --scenario " << opt.scenario << " --targets " << opt.targets << " --scenes "
          << opt.scenes << " --seed " << opt.seed << (opt.threads > 0 ? " --threads " + std::to_string(opt.threads) : "")
          << PlanningBudgetArguments(opt.planning_budget) << NonDefaultArgument("carry-tilt-deg", opt.carry_tilt_deg, kCarriedTiltDeg) << (opt.backend != "sim" ? " --backend " + opt.backend : "")
          << (opt.workers > 0 ? " --workers " + std::to_string(opt.workers) + " --out " + opt.out : "")
          << (opt.job_timeout_s > 0 ? " --job-timeout-s " + Fixed(opt.job_timeout_s, 0) : "");
  return command.str();
}

// One scene's targets as the store keeps them (the `run` verb's trials).
std::vector<TrialRow> SceneTrials(const TaskRunOptions& o, const TaskRunResult& result) {
  nlohmann::json scene = {{"options", {{"planner", o.planner}, {"grasp_control", o.grasp_control},
                                       {"method", o.method}, {"reactive", o.reactive},
                                       {"planning_budget", BudgetJson(o.planning_budget)},
                                       {"carry_tilt_deg", o.carry_tilt_deg}}},
                          {"targets", nlohmann::json::array()}};
  for (const TargetRecord& r : result.targets) scene["targets"].push_back(TargetRecordJson(r));
  return RunResultTrials(scene);
}

// A stage's time from a record's "times" (0 when the turn did not reach it).
double StageTime(const nlohmann::json& record, const std::string& stage, const char* clock) {
  const nlohmann::json& times = record.at("times");
  return times.contains(stage) ? times.at(stage).at(clock).get<double>() : 0.0;
}

// Counts one scene's targets and logs each record with the scene's seed, randomisation and faults.
// A placement's cycle time is the robot's: its simulated execution plus the perception, mapping
// and planning it waits for (wall time on this machine).
void CountScene(const nlohmann::json& scene, const std::vector<std::string>& targets, TaskCounts& counts,
                JsonLines& log) {
  const nlohmann::json& records = scene.at("targets");
  const uint64_t seed = scene.at("seed").get<uint64_t>();
  if (records.size() != targets.size())
    ThrowInvalid("bench task: scene " + std::to_string(seed) + " recorded " + std::to_string(records.size()) +
                 " of its " + std::to_string(targets.size()) + " targets");
  for (const nlohmann::json& r : records) {
    const std::string label = r.at("label").get<std::string>(), cause = r.at("cause").get<std::string>();
    ++counts.causes[label][cause];
    ++counts.owed[label];
    counts.beyond_reach[label] += !r.at("within_reach").get<bool>();
    if (cause != ToString(FailureCause::kNotTried)) {
      double wall = 0;
      for (const auto& [stage, t] : r.at("times").items()) wall += t.at("wall_s").get<double>();
      counts.turn_wall_s.push_back(wall);
    }
    if (cause == ToString(FailureCause::kNone)) {
      const double execute = StageTime(r, "execute", "sim_s");
      counts.execute_sim_s[label].push_back(execute);
      counts.cycle_s[label].push_back(execute + StageTime(r, "perceive", "wall_s") + StageTime(r, "map", "wall_s") +
                                      StageTime(r, "plan", "wall_s"));
    }
    nlohmann::json j = r;
    j["scene_seed"] = seed;
    j["tray_draw"] = scene.at("tray_draw").at("draw");
    if (scene.at("randomization").value("applied", false)) j["randomization"] = scene.at("randomization");
    const nlohmann::json& faults = scene.at("faults");
    if (!faults.at("fired").empty() || !faults.at("never_fired").empty()) j["faults"] = faults;
    log.Append(j);
  }
  counts.rejected_draws += static_cast<int>(scene.at("tray_draw").at("rejected").size());
}

// "53% [41, 65]": a rate and its Wilson 95% interval, in percent.
std::string RateWithInterval(int successes, int n) {
  const Interval ci = WilsonInterval(successes, n);
  return Percent(n ? double(successes) / n : 0, 0) + " [" + Fixed(100 * ci.lo, 0) + ", " + Fixed(100 * ci.hi, 0) + "]";
}

// Table 10: each target's rate of every cause over every scene's target, tried or not (a target
// an earlier turn kept from being tried is the run's failure, not_tried; a scene whose job ended
// without a result fails all its targets), and each placement's cycle time; the rates go to `out`.
void PrintTable10(const std::vector<std::string>& targets, TaskCounts& counts, nlohmann::json& out) {
  MarkdownTable table{{"target", "targets", "beyond reach", "success [95% CI]"}, {}};
  for (FailureCause c : kCauses)
    if (c != FailureCause::kNone) table.columns.push_back(ToString(c));
  table.columns.push_back("cycle s (median)");
  int all_owed = 0, all_success = 0;
  for (const std::string& t : targets) {
    std::map<std::string, int>& causes_of = counts.causes[t];
    const int n = counts.owed[t], successes = causes_of[ToString(FailureCause::kNone)];
    std::vector<std::string> row = {t, std::to_string(n), std::to_string(counts.beyond_reach[t]),
                                    RateWithInterval(successes, n)};
    nlohmann::json causes;
    for (FailureCause c : kCauses) {
      const double rate = n ? double(causes_of[ToString(c)]) / n : 0;
      if (c != FailureCause::kNone) row.push_back(Percent(rate, 0));
      causes[ToString(c)] = rate;
    }
    const Summary cycle = Summarize(counts.cycle_s[t]), execute = Summarize(counts.execute_sim_s[t]);
    row.push_back(cycle.count ? Fixed(cycle.median, 1) : "-");
    table.rows.push_back(row);
    all_owed += n;
    all_success += successes;
    const Interval ci = WilsonInterval(successes, n);
    out["targets"][t] = {{"targets", n}, {"not_tried", causes_of[ToString(FailureCause::kNotTried)]},
                         {"beyond_reach", counts.beyond_reach[t]}, {"success_rate", causes["none"]},
                         {"success_ci95", {ci.lo, ci.hi}}, {"not_recognized_rate", causes["not_recognized"]},
                         {"not_localized_rate", causes["not_localized"]}, {"cause_rates", causes},
                         {"cycle_time_s", {{"median", cycle.median}, {"p95", cycle.p95}, {"count", cycle.count}}},  // a wall time: wall_time
                         {"execute_sim_s", {{"median", execute.median}, {"p95", execute.p95}}}};
  }
  PrintTable(std::cout, table);
  const Summary time = Summarize(counts.turn_wall_s);
  const Interval ci = WilsonInterval(all_success, all_owed);
  out["success_rate"] = all_owed ? double(all_success) / all_owed : 0;
  out["success_ci95"] = {ci.lo, ci.hi};
  out["time_s"]["placement"] = {{"median", time.median}, {"p95", time.p95}, {"count", time.count}};
  out["failed_jobs"] = counts.failed_jobs;
  std::cout << "\nsuccess " << RateWithInterval(all_success, all_owed) << " (" << all_success << "/" << all_owed
            << "); wall time per tried target's turn: median " << Fixed(time.median, 1) << " s, p95 "
            << Fixed(time.p95, 1) << " s\n"
            << "cycle: the placement's simulated execution plus the perception, mapping and planning wall time\n";
  for (const std::string& f : counts.failed_jobs) std::cout << "scene job without a result (its targets fail): " << f << "\n";
}

// The scenes as the jobs of a batch in opt.out, `workers` at once (resuming what a killed run left),
// then each counted from its result.json; a job without a result fails every target it owed.
void RunScenesAsBatch(const TaskBenchOptions& opt, const std::vector<std::string>& targets, TaskCounts& counts) {
  BatchRunOptions b;
  b.spec.verb = "run";
  b.spec.scenarios = {std::filesystem::absolute(opt.scenario).string()};
  b.seeds = std::to_string(opt.seed) + ":" + std::to_string(opt.seed + opt.scenes - 1);
  b.targets = opt.targets;
  b.options = {"video-fps=0"};
  if (opt.planning_budget.queries > 0) b.options.push_back("planning-queries=" + std::to_string(opt.planning_budget.queries));
  if (opt.planning_budget.wall_s > 0) b.options.push_back("planning-time-s=" + Fixed(opt.planning_budget.wall_s, 6));
  if (opt.carry_tilt_deg != kCarriedTiltDeg) b.options.push_back("carry-tilt-deg=" + Fixed(opt.carry_tilt_deg, 6));
  b.workers = opt.workers;
  b.threads_per_job = 1;
  b.timeout_s = opt.job_timeout_s;
  b.out = opt.out;
  RunBatch(b);
  // Opened only now: a batch the folder refuses (another batch's) leaves its runs.jsonl as it was.
  JsonLines log(opt.out, "runs.jsonl");
  for (const JobRow& row : ResultStore::Open(opt.out, false).AllJobs()) {
    if (row.job.verb != "run") continue;
    const std::string file = (std::filesystem::path(opt.out) / row.out_dir / "result.json").string();
    std::ifstream in(file);
    if (row.status != JobStatus::kDone || !in) {
      for (const std::string& t : targets) ++counts.owed[t];
      counts.failed_jobs.push_back("seed " + std::to_string(row.job.seed) + " (" + ToString(row.status) + ")");
      continue;
    }
    CountScene(MergeWallTime(nlohmann::json::parse(in)), targets, counts, log);  // the wall times back in place
  }
}

}  // namespace

void RunTaskBench(TaskBenchOptions opt) {
  if (opt.scenes < 1) ThrowInvalid("--scenes must be at least 1");
  if (opt.backend != "sim" && opt.scenes != 1)
    ThrowInvalid("--backend " + opt.backend + ": a served cell serves one scene, so --scenes must be 1 (its seed: --seed); "
                 "restock bench link serves each seed itself");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_task.yaml";
  const std::vector<std::string> targets = SplitCommaList(opt.targets);
  if (targets.empty()) ThrowInvalid("--targets names no product");
  const std::string command = TaskCommand(opt);
  PrintBenchHeader(std::cout, command,
                   opt.workers > 0 ? std::to_string(opt.workers) + " scenes at once, each on 1 thread"
                                   : "one scene at a time, perception on " + std::to_string(omp_get_max_threads()) + " threads");
  if (opt.workers > 0 && opt.out.empty()) ThrowInvalid("--workers runs the scenes as a batch in --out: give --out");
  if (opt.workers > 0 && opt.backend != "sim") ThrowInvalid("--workers runs scenes in the simulator; --backend serves one");
  TaskCounts counts;
  if (opt.workers > 0) {
    RunScenesAsBatch(opt, targets, counts);
  } else {
    JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
    BenchStore store(opt.out, "bench-task", command);  // the batch store's format: regress and report read it
    GlContext gl;
    for (int k = 0; k < opt.scenes; ++k) {
      TaskRunOptions o;
      o.scenario = opt.scenario;
      o.seed = opt.seed + k;
      o.targets = targets;
      o.backend = opt.backend;
      o.planning_budget = opt.planning_budget;
      o.carry_tilt_deg = opt.carry_tilt_deg;
      store.Start();
      const TaskRunResult result = RunShelfRefill(o, gl);
      store.Record(opt.scenario, result.seed, {{"targets", opt.targets}}, SceneTrials(o, result));
      CountScene(SceneRecordJson(result), targets, counts, log);
      std::cerr << "scene " << k + 1 << "/" << opt.scenes << " (seed " << result.seed << "):" << OutcomeLine(result)
                << (result.stopped_early.empty() ? "" : "; stopped early " + result.stopped_early.substr(0, 100)) << "\n";
    }
  }
  nlohmann::json out = BenchSummary(command);
  out["threads"] = opt.workers > 0 ? 1 : omp_get_max_threads();
  out["workers"] = opt.workers;
  out["seeds"] = {opt.seed, opt.seed + opt.scenes - 1};
  out["planning_budget"] = BudgetJson(opt.planning_budget);
  std::cout << "\n" << opt.scenes << " scenes, seeds " << opt.seed << ".." << opt.seed + opt.scenes - 1
            << " (Table 10; rates over every scene's targets, a target not tried counting as a failure; success\n"
            << "with its Wilson 95% interval; beyond reach: targets no grasp of which has an IK solution at all\n"
            << "from their true pose, a ground-truth count)\n\n";
  PrintTable10(targets, counts, out);
  out["rejected_draws"] = counts.rejected_draws;
  std::cout << "tray draws rejected by the reach check (sim/task/scene_draw.h): " << counts.rejected_draws << " over "
            << opt.scenes << " scenes\n";
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
