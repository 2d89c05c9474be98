// `restock bench task`: the paper's Table 10. Seeded scenes of the whole task (sim/task/task_run.h),
// every target's outcome and cause counted per product, wall time per placement.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "batch/verb_results.h"
#include "batch/result_json.h"
#include "cli/bench_context.h"
#include "cli/bench_store.h"
#include "sim/task/task_records.h"
#include "cli/verbs.h"
#include "core/common/statistics.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/task_run.h"

namespace restock {
namespace {

struct TaskBenchOptions {
  std::string scenario;
  std::string targets = "E,F,I,K";
  int scenes = 20;
  uint64_t seed = 1;
  int threads = 0;  // 0: every hardware thread
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;
  std::string backend = "sim";
  std::string json;
  std::string out;
};

// Every cause in the order of the list, success first.
const std::vector<FailureCause> kCauses = {
    FailureCause::kNone,      FailureCause::kNotRecognized, FailureCause::kNotLocalized, FailureCause::kNoGrasp,
    FailureCause::kNoPlan,    FailureCause::kCollision,     FailureCause::kSlipped,      FailureCause::kDropped,
    FailureCause::kMisplaced, FailureCause::kTimeout,       FailureCause::kLinkLost};

void RunTaskBench(TaskBenchOptions opt) {
  if (opt.scenes < 1) ThrowInvalid("--scenes must be at least 1");
  if (opt.backend != "sim" && opt.scenes != 1)
    ThrowInvalid("--backend " + opt.backend + ": a served cell serves one scene, so --scenes must be 1 (its seed: --seed); "
                 "restock bench link serves each seed itself");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/bench_task.yaml";
  const std::vector<std::string> targets = TargetList(opt.targets);
  if (targets.empty()) ThrowInvalid("--targets names no product");
  std::ofstream log;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    log.open(opt.out + "/runs.jsonl");  // every target's record as it finishes: a kill loses nothing done
  }
  std::ostringstream command;
  command << "restock bench task --scenario " << opt.scenario << " --targets " << opt.targets << " --scenes "
          << opt.scenes << " --seed " << opt.seed << (opt.threads > 0 ? " --threads " + std::to_string(opt.threads) : "")
          << PlanningBudgetArguments(opt.planning_budget) << (opt.backend != "sim" ? " --backend " + opt.backend : "");
  std::cout << "# " << command.str() << "\n# " << MachineLine() << "; one scene at a time, perception on "
            << omp_get_max_threads() << " threads\n";
  BenchStore store(opt.out, "bench-task", command.str());  // the batch store's format: regress and report read it
  GlContext gl;
  std::map<std::string, std::map<FailureCause, int>> counts;
  std::map<std::string, int> tried, not_tried, beyond_reach;
  std::vector<double> wall;
  for (int k = 0; k < opt.scenes; ++k) {
    TaskRunOptions o;
    o.scenario = opt.scenario;
    o.seed = opt.seed + k;
    o.targets = targets;
    o.backend = opt.backend;
    o.planning_budget = opt.planning_budget;
    store.Start();
    const TaskRunResult result = RunShelfRefill(o, gl);
    nlohmann::json scene = {{"options", {{"planner", o.planner}, {"grasp_control", o.grasp_control},
                                         {"method", o.method}, {"reactive", o.reactive},
                                         {"planning_budget", BudgetJson(o.planning_budget)}}},
                            {"targets", nlohmann::json::array()}};
    for (const TargetRecord& r : result.targets) scene["targets"].push_back(TargetRecordJson(r));
    store.Record(opt.scenario, result.seed, {{"targets", opt.targets}}, RunResultTrials(scene));
    for (const TargetRecord& r : result.targets) {
      ++counts[r.label][r.cause];
      ++tried[r.label];
      beyond_reach[r.label] += !r.within_reach;
      wall.push_back(TurnWallSeconds(r));
      if (log.is_open()) {
        nlohmann::json j = TargetRecordJson(r);
        j["scene_seed"] = result.seed;
        if (result.randomization.applied) j["randomization"] = RandomizationJson(result.randomization);
        if (!result.faults_fired.empty() || !result.faults_unfired.empty()) j["faults"] = FaultsJson(result);
        log << j.dump() << std::endl;
      }
    }
    for (size_t i = result.targets.size(); i < targets.size(); ++i) ++not_tried[targets[i]];
    std::cerr << "scene " << k + 1 << "/" << opt.scenes << " (seed " << result.seed << "):";
    for (const TargetRecord& r : result.targets) std::cerr << " " << r.label << " " << ToString(r.cause);
    if (!result.stopped_early.empty()) std::cerr << "; stopped early " << result.stopped_early.substr(0, 100);
    std::cerr << "\n";
  }
  nlohmann::json out;
  out["command"] = command.str();
  out["machine"] = MachineLine();
  out["threads"] = omp_get_max_threads();
  out["seeds"] = {opt.seed, opt.seed + opt.scenes - 1};
  out["planning_budget"] = BudgetJson(opt.planning_budget);
  std::cout << "\n" << opt.scenes << " scenes, seeds " << opt.seed << ".." << opt.seed + opt.scenes - 1
            << " (Table 10; rates over the targets tried; beyond reach: tried targets\n"
            << "no grasp of which has an IK solution at all from their true pose, a ground-truth count)\n\n"
            << "| target | tried | not tried | beyond reach |";
  for (FailureCause c : kCauses) std::cout << " " << (c == FailureCause::kNone ? "success" : ToString(c)) << " |";
  std::cout << "\n|---|---|---|---|";
  for (size_t i = 0; i < kCauses.size(); ++i) std::cout << "---|";
  std::cout << "\n" << std::fixed << std::setprecision(0);
  int all_tried = 0, all_success = 0;
  for (const std::string& t : targets) {
    const int n = tried[t];
    std::cout << "| " << t << " | " << n << " | " << not_tried[t] << " | " << beyond_reach[t] << " |";
    nlohmann::json causes;
    for (FailureCause c : kCauses) {
      const int m = counts[t][c];
      const double rate = n ? double(m) / n : 0;
      std::cout << " " << 100 * rate << "% |";
      causes[ToString(c)] = rate;
    }
    std::cout << "\n";
    all_tried += n;
    all_success += counts[t][FailureCause::kNone];
    out["targets"][t] = {{"tried", n}, {"not_tried", not_tried[t]}, {"beyond_reach", beyond_reach[t]},
                         {"success_rate", causes["none"]},
                         {"not_recognized_rate", causes["not_recognized"]},
                         {"not_localized_rate", causes["not_localized"]}, {"cause_rates", causes}};
  }
  const Summary time = Summarize(wall);
  out["success_rate"] = all_tried ? double(all_success) / all_tried : 0;
  out["time_s"]["placement"] = {{"median", time.median}, {"p95", time.p95}, {"count", time.count}};
  std::cout << std::setprecision(1) << "\nsuccess " << 100 * out["success_rate"].get<double>() << "% (" << all_success
            << "/" << all_tried << "); wall time per target's turn: median " << time.median << " s, p95 " << time.p95
            << " s\n";
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace

void AddBenchTaskVerb(CLI::App* bench) {
  auto opt = std::make_shared<TaskBenchOptions>();
  auto* verb = bench->add_subcommand("task", "The whole task on seeded scenes: Table 10's success and causes per "
                                             "target, wall time per placement");
  verb->add_option("--scenario", opt->scenario, "Scene (default: scenes/bench_task.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--targets", opt->targets, "Tray labels in order, comma-separated (default E,F,I,K)");
  verb->add_option("--scenes", opt->scenes, "Seeded scenes (default 20)");
  verb->add_option("--seed", opt->seed, "First scene's seed (default 1)");
  AddThreadsOption(verb, &opt->threads);
  AddPlanningBudgetOptions(verb, &opt->planning_budget);
  verb->add_option("--backend", opt->backend, "sim (default) or remote://HOST:PORT: a served cell (restock serve --seed S) with --scenes 1 --seed S");
  verb->add_option("--json", opt->json, "Write the summary as JSON");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl (every target's record as it finishes) and store.sqlite (the batch store's "
                                    "format, for restock regress and report)");
  verb->callback([opt] { RunTaskBench(*opt); });
}

}  // namespace restock
