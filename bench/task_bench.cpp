#include "bench/task_bench.h"

#include <omp.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "batch/comparison_statistics.h"
#include "batch/result_json.h"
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
  std::map<std::string, std::map<FailureCause, int>> causes;
  std::map<std::string, int> owed, beyond_reach;  // owed: every scene's target, tried or not
  std::vector<double> turn_wall_s;
  int rejected_draws = 0;  // tray draws the reach check rejected, over every scene
};

std::string TaskCommand(const TaskBenchOptions& opt) {
  std::ostringstream command;
  command << "restock bench task --scenario " << opt.scenario << " --targets " << opt.targets << " --scenes "
          << opt.scenes << " --seed " << opt.seed << (opt.threads > 0 ? " --threads " + std::to_string(opt.threads) : "")
          << PlanningBudgetArguments(opt.planning_budget) << (opt.backend != "sim" ? " --backend " + opt.backend : "");
  return command.str();
}

// One scene's targets as the store keeps them (the `run` verb's trials).
std::vector<TrialRow> SceneTrials(const TaskRunOptions& o, const TaskRunResult& result) {
  nlohmann::json scene = {{"options", {{"planner", o.planner}, {"grasp_control", o.grasp_control},
                                       {"method", o.method}, {"reactive", o.reactive},
                                       {"planning_budget", BudgetJson(o.planning_budget)}}},
                          {"targets", nlohmann::json::array()}};
  for (const TargetRecord& r : result.targets) scene["targets"].push_back(TargetRecordJson(r));
  return RunResultTrials(scene);
}

// Counts one scene's targets and logs each record with the scene's seed, randomisation and faults.
void CountScene(const TaskRunResult& result, const std::vector<std::string>& targets, TaskCounts& counts,
                JsonLines& log) {
  if (result.targets.size() != targets.size())
    ThrowInvalid("bench task: scene " + std::to_string(result.seed) + " recorded " +
                 std::to_string(result.targets.size()) + " of its " + std::to_string(targets.size()) + " targets");
  for (const TargetRecord& r : result.targets) {
    ++counts.causes[r.label][r.cause];
    ++counts.owed[r.label];
    counts.beyond_reach[r.label] += !r.within_reach;
    if (r.cause != FailureCause::kNotTried) counts.turn_wall_s.push_back(TurnWallSeconds(r));
    nlohmann::json j = TargetRecordJson(r);
    j["scene_seed"] = result.seed;
    j["tray_draw"] = result.layout_draw;
    if (result.randomization.applied) j["randomization"] = RandomizationJson(result.randomization);
    if (!result.faults_fired.empty() || !result.faults_unfired.empty()) j["faults"] = FaultsJson(result);
    log.Append(j);
  }
  counts.rejected_draws += static_cast<int>(result.rejected_draws.size());
}



// "53% [41, 65]": a rate and its Wilson 95% interval, in percent.
std::string RateWithInterval(int successes, int n) {
  const Interval ci = WilsonInterval(successes, n);
  return Percent(n ? double(successes) / n : 0, 0) + " [" + Fixed(100 * ci.lo, 0) + ", " + Fixed(100 * ci.hi, 0) + "]";
}

// Table 10: each target's rate of every cause over every scene's target, tried or not (a target
// an earlier turn kept from being tried is the run's failure, not_tried); the rates go to `out`.
void PrintTable10(const std::vector<std::string>& targets, TaskCounts& counts, nlohmann::json& out) {
  MarkdownTable table{{"target", "targets", "beyond reach", "success [95% CI]"}, {}};
  for (FailureCause c : kCauses)
    if (c != FailureCause::kNone) table.columns.push_back(ToString(c));
  int all_owed = 0, all_success = 0;
  for (const std::string& t : targets) {
    const int n = counts.owed[t], successes = counts.causes[t][FailureCause::kNone];
    std::vector<std::string> row = {t, std::to_string(n), std::to_string(counts.beyond_reach[t]),
                                    RateWithInterval(successes, n)};
    nlohmann::json causes;
    for (FailureCause c : kCauses) {
      const double rate = n ? double(counts.causes[t][c]) / n : 0;
      if (c != FailureCause::kNone) row.push_back(Percent(rate, 0));
      causes[ToString(c)] = rate;
    }
    table.rows.push_back(row);
    all_owed += n;
    all_success += successes;
    const Interval ci = WilsonInterval(successes, n);
    out["targets"][t] = {{"targets", n}, {"not_tried", counts.causes[t][FailureCause::kNotTried]},
                         {"beyond_reach", counts.beyond_reach[t]}, {"success_rate", causes["none"]},
                         {"success_ci95", {ci.lo, ci.hi}}, {"not_recognized_rate", causes["not_recognized"]},
                         {"not_localized_rate", causes["not_localized"]}, {"cause_rates", causes}};
  }
  PrintTable(std::cout, table);
  const Summary time = Summarize(counts.turn_wall_s);
  const Interval ci = WilsonInterval(all_success, all_owed);
  out["success_rate"] = all_owed ? double(all_success) / all_owed : 0;
  out["success_ci95"] = {ci.lo, ci.hi};
  out["time_s"]["placement"] = {{"median", time.median}, {"p95", time.p95}, {"count", time.count}};
  std::cout << "\nsuccess " << RateWithInterval(all_success, all_owed) << " (" << all_success << "/" << all_owed
            << "); wall time per tried target's turn: median " << Fixed(time.median, 1) << " s, p95 "
            << Fixed(time.p95, 1) << " s\n";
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
                   "one scene at a time, perception on " + std::to_string(omp_get_max_threads()) + " threads");
  JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
  BenchStore store(opt.out, "bench-task", command);  // the batch store's format: regress and report read it
  GlContext gl;
  TaskCounts counts;
  for (int k = 0; k < opt.scenes; ++k) {
    TaskRunOptions o;
    o.scenario = opt.scenario;
    o.seed = opt.seed + k;
    o.targets = targets;
    o.backend = opt.backend;
    o.planning_budget = opt.planning_budget;
    store.Start();
    const TaskRunResult result = RunShelfRefill(o, gl);
    store.Record(opt.scenario, result.seed, {{"targets", opt.targets}}, SceneTrials(o, result));
    CountScene(result, targets, counts, log);
    std::cerr << "scene " << k + 1 << "/" << opt.scenes << " (seed " << result.seed << "):" << OutcomeLine(result)
              << (result.stopped_early.empty() ? "" : "; stopped early " + result.stopped_early.substr(0, 100)) << "\n";
  }
  nlohmann::json out = BenchSummary(command);
  out["threads"] = omp_get_max_threads();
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
