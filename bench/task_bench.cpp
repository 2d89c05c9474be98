#include "bench/task_bench.h"

#include <omp.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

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
    FailureCause::kMisplaced, FailureCause::kTimeout,       FailureCause::kLinkLost};

// What the table counts, target by target, over the scenes.
struct TaskCounts {
  std::map<std::string, std::map<FailureCause, int>> causes;
  std::map<std::string, int> tried, not_tried, beyond_reach;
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
  for (const TargetRecord& r : result.targets) {
    ++counts.causes[r.label][r.cause];
    ++counts.tried[r.label];
    counts.beyond_reach[r.label] += !r.within_reach;
    counts.turn_wall_s.push_back(TurnWallSeconds(r));
    nlohmann::json j = TargetRecordJson(r);
    j["scene_seed"] = result.seed;
    j["tray_draw"] = result.layout_draw;
    if (result.randomization.applied) j["randomization"] = RandomizationJson(result.randomization);
    if (!result.faults_fired.empty() || !result.faults_unfired.empty()) j["faults"] = FaultsJson(result);
    log.Append(j);
  }
  for (size_t i = result.targets.size(); i < targets.size(); ++i) ++counts.not_tried[targets[i]];
  counts.rejected_draws += static_cast<int>(result.rejected_draws.size());
}



// Table 10: each target's rate of every cause over the times it was tried; the rates go to `out`.
void PrintTable10(const std::vector<std::string>& targets, TaskCounts& counts, nlohmann::json& out) {
  MarkdownTable table{{"target", "tried", "not tried", "beyond reach"}, {}};
  for (FailureCause c : kCauses) table.columns.push_back(c == FailureCause::kNone ? "success" : ToString(c));
  int all_tried = 0, all_success = 0;
  for (const std::string& t : targets) {
    const int n = counts.tried[t];
    std::vector<std::string> row = {t, std::to_string(n), std::to_string(counts.not_tried[t]),
                                    std::to_string(counts.beyond_reach[t])};
    nlohmann::json causes;
    for (FailureCause c : kCauses) {
      const double rate = n ? double(counts.causes[t][c]) / n : 0;
      row.push_back(Percent(rate, 0));
      causes[ToString(c)] = rate;
    }
    table.rows.push_back(row);
    all_tried += n;
    all_success += counts.causes[t][FailureCause::kNone];
    out["targets"][t] = {{"tried", n}, {"not_tried", counts.not_tried[t]}, {"beyond_reach", counts.beyond_reach[t]},
                         {"success_rate", causes["none"]}, {"not_recognized_rate", causes["not_recognized"]},
                         {"not_localized_rate", causes["not_localized"]}, {"cause_rates", causes}};
  }
  PrintTable(std::cout, table);
  const Summary time = Summarize(counts.turn_wall_s);
  out["success_rate"] = all_tried ? double(all_success) / all_tried : 0;
  out["time_s"]["placement"] = {{"median", time.median}, {"p95", time.p95}, {"count", time.count}};
  std::cout << "\nsuccess " << Percent(out["success_rate"].get<double>()) << " (" << all_success << "/" << all_tried
            << "); wall time per target's turn: median " << Fixed(time.median, 1) << " s, p95 " << Fixed(time.p95, 1)
            << " s\n";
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
            << " (Table 10; rates over the targets tried; beyond reach: tried targets\n"
            << "no grasp of which has an IK solution at all from their true pose, a ground-truth count)\n\n";
  PrintTable10(targets, counts, out);
  out["rejected_draws"] = counts.rejected_draws;
  std::cout << "tray draws rejected by the reach check (sim/task/scene_draw.h): " << counts.rejected_draws << " over "
            << opt.scenes << " scenes\n";
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
