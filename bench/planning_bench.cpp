#include "bench/planning_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "batch/build_info.h"
#include "batch/result_json.h"
#include "bench/common/bench_output.h"
#include "bench/common/bench_store.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "bench/planning_problems.h"
#include "core/common/number_text.h"
#include "core/common/statistics.h"
#include "core/viz/charts.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/planning_scene.h"
#include "sim/task/scene_capture.h"

namespace restock {
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json RunJson(const PlanningRun& r) {
  return {{"planner", r.planner}, {"trial", r.trial}, {"scenario", kPlanningScenarios[r.scenario]}, {"solved", r.solved},
          {"valid", r.valid}, {"time_s", r.time_s}, {"solved_s", r.solved_s}, {"path_length_rad", r.length_rad},
          {"jerk_mean", r.jerk_mean}, {"jerk_max", r.jerk_max}, {"min_clearance_m", r.clearance_m},
          {"starting_path", r.starting_path}, {"iterations", r.iterations}, {"optimised", r.optimised},
          {"error", r.error}};
}

// Success within a budget: a valid path in hand by then. Every planner runs once with the largest
// budget and stops at its first solution, so a run with a shorter budget is the same run cut
// short: it would have returned that path, smoothed only for the time left (the smoothing keeps
// it valid and stops at the deadline).
bool SolvedWithin(const PlanningRun& r, double budget_s) { return r.valid && r.solved_s <= budget_s; }

// A run as the batch store keeps it: grouped by problem and planner; success is a path that
// re-checks valid, as the table counts it.
TrialRow StoreTrial(const PlanningRun& r) {
  TrialRow row;
  row.target = kPlanningScenarios[r.scenario];
  row.planner = r.planner;
  row.success = r.valid;
  row.cause = r.valid ? "" : r.solved ? "invalid_path" : "no_path";
  row.wall_s = r.time_s;
  row.metrics = MetricsText({{"path_length_rad", r.length_rad}, {"jerk_mean", r.jerk_mean},
                             {"min_clearance_m", r.clearance_m}});
  return row;
}

// One planner's runs in OMPL's benchmark log format.
void WriteOmplRuns(std::ofstream& f, const std::string& name, const std::vector<PlanningRun>& runs) {
  f << "geometric_" << name << "\n0 common properties\n";
  f << "8 properties for each run\nclearance REAL\njerk max REAL\nscenario INTEGER\nsolution length REAL\n"
       "solved BOOLEAN\nstatus ENUM\ntime REAL\ntrial INTEGER\n";
  size_t n = 0;
  for (const auto& r : runs) n += r.planner == name;
  f << n << " runs\n";
  for (const auto& r : runs) {
    if (r.planner != name) continue;
    f << (r.solved ? std::to_string(r.clearance_m) : "") << "; " << (r.solved ? std::to_string(r.jerk_max) : "")
      << "; " << r.scenario << "; " << (r.solved ? std::to_string(r.length_rad) : "") << "; " << (r.valid ? 1 : 0)
      << "; " << (r.valid ? 6 : 4) << "; " << r.time_s << "; " << r.trial << "; \n";
  }
  f << ".\n";
}

// OMPL's benchmark log (ompl::tools::Benchmark::saveResultsToStream, OMPL 1.5), so that
// ompl_benchmark_statistics.py and Planner Arena read our runs.
void WriteOmplLog(const std::string& path, const std::vector<PlanningRun>& runs, const PlanningBenchOptions& opt,
                  double total_s) {
  std::ofstream f(path);
  if (!f) ThrowInvalid("cannot write '" + path + "'");
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  f << "OMPL version " << OmplVersion() << "\nExperiment restock_planning\nRunning on " << HostName() << "\nStarting at "
    << date << "\n";
  const size_t per_planner = opt.planners.empty() ? 0 : runs.size() / opt.planners.size();
  f << "<<<|\nrestock bench planning: " << per_planner / kPlanningScenarioCount << " trials x " << kPlanningScenarioCount
    << " scenarios, scenario file " << opt.scenario << "\n|>>>\n<<<|\n|>>>\n";
  // No run has a memory limit of its own: the machine's physical memory is the one that holds.
  const double machine_mb = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
  f << opt.seed << " is the random seed\n" << opt.budgets_s.back() << " seconds per run\n"
    << static_cast<long>(machine_mb) << " MB per run\n";
  f << per_planner << " runs per planner\n" << total_s << " seconds spent to collect the data\n";
  f << "1 enum type\nstatus|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
       "Approximate solution|Exact solution|Crash|Abort|Infeasible\n";
  f << opt.planners.size() << " planners\n";
  for (const auto& name : opt.planners) WriteOmplRuns(f, name, runs);
}

// "0.1", "0.25", "1", "5": the JSON key of a budget.
std::string BudgetKey(double budget_s) {
  std::ostringstream k;
  k << budget_s;
  return k.str();
}

// The budgets as a table's columns ("0.1 s", ...).
std::vector<std::string> BudgetColumns(std::vector<std::string> first, const std::vector<double>& budgets) {
  for (double b : budgets) first.push_back(BudgetKey(b) + " s");
  return first;
}

// Success against budget, one row per planner (the curves of OMPL's Planner Arena, as a table).
void PrintBudgetTable(const std::vector<std::string>& planners, const std::vector<double>& budgets,
                      const nlohmann::json& out) {
  std::cout << "\nsuccess within a wall-time budget:\n";
  MarkdownTable table{BudgetColumns({"planner"}, budgets), {}};
  for (const auto& name : planners) {
    std::vector<std::string> row = {name};
    for (double b : budgets) row.push_back(Percent(out["planners"][name]["success_at_s"][BudgetKey(b)].get<double>()));
    table.rows.push_back(row);
  }
  PrintTable(std::cout, table);
}

// Where the answers came from: each starting path's share of the valid answers, and STOMP's work.
void PrintStartingPaths(const std::vector<std::string>& planners, const std::vector<PlanningRun>& runs) {
  std::cout << "\nstarting paths of the valid answers (\"own\": the OMPL planner's own path):\n";
  MarkdownTable table{{"planner", "answers", "from", "optimised", "iterations median"}, {}};
  for (const auto& name : planners) {
    std::map<std::string, int> from;
    std::vector<double> iterations;
    int answers = 0, optimised = 0;
    for (const auto& r : runs) {
      if (r.planner != name || !r.valid) continue;
      ++answers;
      ++from[r.starting_path.empty() ? "own" : r.starting_path];
      optimised += r.optimised;
      iterations.push_back(r.iterations);
    }
    std::string list;
    for (const auto& [path, count] : from) list += (list.empty() ? "" : ", ") + path + " " + std::to_string(count);
    table.rows.push_back({name, std::to_string(answers), list, std::to_string(optimised),
                          Fixed(Summarize(iterations).median, 0)});
  }
  PrintTable(std::cout, table);
}

// Whether a run's answer is a starting path taken as it was (the same check for every planner).
bool TookAStartingPath(const PlanningRun& r) { return r.valid && !r.starting_path.empty() && !r.optimised; }

// The problems no starting path solves, where each planner plans on its own: success against
// budget, time and jerk on exactly those problems, for every planner alike.
void PrintHardProblems(const std::vector<std::string>& planners, const std::vector<double>& budgets,
                       const std::vector<PlanningRun>& runs, nlohmann::json& out) {
  std::set<std::pair<int, int>> easy;
  for (const auto& r : runs)
    if (TookAStartingPath(r)) easy.insert({r.trial, r.scenario});
  std::cout << "\nproblems no starting path solves (each planner on its own):\n";
  MarkdownTable table{BudgetColumns({"planner", "problems"}, budgets), {}};
  table.columns.push_back("time to path median [s]");
  table.columns.push_back("jerk mean [rad/s^3]");
  for (const auto& name : planners) {
    std::vector<double> times, jerk;
    std::vector<int> ok(budgets.size(), 0);
    int n = 0;
    for (const auto& r : runs) {
      if (r.planner != name || easy.count({r.trial, r.scenario})) continue;
      ++n;
      times.push_back(r.valid ? r.solved_s : r.time_s);
      if (r.valid) jerk.push_back(r.jerk_mean);
      for (size_t i = 0; i < budgets.size(); ++i) ok[i] += SolvedWithin(r, budgets[i]);
    }
    std::vector<std::string> row = {name, std::to_string(n)};
    for (size_t i = 0; i < budgets.size(); ++i) {
      const double rate = n ? double(ok[i]) / n : 0.0;
      out["planners"][name]["hard_success_at_s"][BudgetKey(budgets[i])] = rate;
      row.push_back(Percent(rate));
    }
    out["planners"][name]["hard_problems"] = n;
    out["planners"][name]["hard_jerk_mean"] = Summarize(jerk).mean;
    row.push_back(Fixed(Summarize(times).median, 3));
    row.push_back(Fixed(Summarize(jerk).mean, 1));
    table.rows.push_back(row);
  }
  PrintTable(std::cout, table);
}

// Success by scenario, one row per planner.
void PrintScenarioTable(const std::vector<std::string>& planners, const nlohmann::json& out) {
  std::cout << "\nsuccess by scenario:\n";
  MarkdownTable table{{"planner"}, {}};
  for (const char* s : kPlanningScenarios) table.columns.push_back(s);
  for (const auto& name : planners) {
    std::vector<std::string> row = {name};
    for (const char* s : kPlanningScenarios)
      row.push_back(Percent(out["planners"][name]["success_by_scenario"][s].get<double>(), 0));
    table.rows.push_back(row);
  }
  PrintTable(std::cout, table);
}

// One planner's row of the main table over every problem; its JSON entry goes to `out`.
std::vector<std::string> PlannerRow(const std::string& name, const std::vector<PlanningRun>& runs,
                                    const std::vector<double>& budgets, nlohmann::json& out) {
  std::vector<double> times, path_times, lengths, jerk_mean, jerk_max, clearance;
  int valid = 0, n = 0;
  std::map<int, std::pair<int, int>> by_scenario;  // valid, runs
  for (const auto& r : runs) {
    if (r.planner != name) continue;
    ++n;
    by_scenario[r.scenario].first += r.valid;
    ++by_scenario[r.scenario].second;
    times.push_back(r.time_s);
    path_times.push_back(r.valid ? r.solved_s : r.time_s);  // a failure took its whole call
    if (!r.valid) continue;
    ++valid;
    lengths.push_back(r.length_rad);
    jerk_mean.push_back(r.jerk_mean);
    jerk_max.push_back(r.jerk_max);
    clearance.push_back(r.clearance_m);
  }
  const double rate = n ? double(valid) / n : 0;
  const Summary t = Summarize(times), tp = Summarize(path_times), l = Summarize(lengths), jm = Summarize(jerk_mean),
                jx = Summarize(jerk_max), c = Summarize(clearance);
  nlohmann::json per_scenario;
  for (int k = 0; k < kPlanningScenarioCount; ++k) {
    const auto [ok, m] = by_scenario[k];
    per_scenario[kPlanningScenarios[k]] = m ? double(ok) / m : 0.0;
  }
  out["planners"][name] = {{"success_rate", rate}, {"runs", n}, {"time_s_median", t.median},
                           {"time_s_p95", t.p95}, {"path_time_s_median", tp.median}, {"path_time_s_p95", tp.p95},
                           {"path_length_median", l.median}, {"jerk_mean", jm.mean}, {"jerk_max", jx.max},
                           {"min_clearance_m_median", c.median}, {"success_by_scenario", per_scenario}};
  for (double budget : budgets) {
    int ok = 0;
    for (const auto& r : runs) ok += r.planner == name && SolvedWithin(r, budget);
    out["planners"][name]["success_at_s"][BudgetKey(budget)] = n ? double(ok) / n : 0.0;
  }
  return {name, Percent(rate), Fixed(tp.median, 3), Fixed(tp.p95, 3), Fixed(t.median, 3), Fixed(l.median, 3),
          Fixed(jm.mean, 1), Fixed(jx.max, 1), Fixed(c.median * 1000, 1)};
}

// The success-against-budget curves, one per planner, budgets on a log scale.
Image BudgetChart(const std::vector<std::string>& planners, const std::vector<double>& budgets,
                  const nlohmann::json& out, int trials) {
  std::vector<Series> curves;
  for (size_t i = 0; i < planners.size(); ++i) {
    Series s;
    s.name = planners[i];
    s.colour = LabelColour(static_cast<int>(i) + 1);
    for (double b : budgets) {
      s.x.push_back(std::log10(b));
      s.y.push_back(100 * out["planners"][planners[i]]["success_at_s"][BudgetKey(b)].get<double>());
    }
    curves.push_back(std::move(s));
  }
  return LineChart(curves, "planning success against wall-time budget (" + std::to_string(trials) + " trials x 5 problems)",
                   "budget [log10 s]", "success [%]");
}

// The charts and OMPL's log in the --out folder.
void WritePlanningFiles(const PlanningBenchOptions& opt, const std::vector<PlanningRun>& runs, const nlohmann::json& out,
                        int trials, double total_s) {
  std::vector<double> rates;
  for (const auto& name : opt.planners) rates.push_back(100 * out["planners"][name]["success_rate"].get<double>());
  ThrowIfError(WritePng(BudgetChart(opt.planners, opt.budgets_s, out, trials), opt.out + "/success_vs_budget.png"));
  ThrowIfError(WritePng(BarChart(opt.planners, rates,
                                 "planning success over five scenarios (" + std::to_string(trials) + " trials)",
                                 "success [%]", 100),
                        opt.out + "/success_rates.png"));
  WriteOmplLog(opt.out + "/ompl_benchmark.log", runs, opt, total_s);
}

// Checks the options and fills in their defaults; budgets sorted, the largest last.
void CheckPlanningOptions(PlanningBenchOptions& opt) {
  if (opt.trials < 1) ThrowInvalid("--trials must be at least 1");
  if (opt.budgets_s.empty()) ThrowInvalid("--budgets: give at least one budget");
  for (double b : opt.budgets_s)
    if (!(b > 0) || !std::isfinite(b)) ThrowInvalid("--budgets: " + std::to_string(b) + " s is not a positive time");
  std::sort(opt.budgets_s.begin(), opt.budgets_s.end());
  if (!(opt.margin_m >= 0) || !std::isfinite(opt.margin_m)) ThrowInvalid("--margin must be >= 0 m");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/default.yaml";
  if (opt.planners.empty()) opt.planners = JointPlannerNames();
  for (const auto& p : opt.planners)
    if (Status s = CheckPlannerName(p); !s.ok()) ThrowInvalid("--planners: " + s.error().message);
}

std::string PlanningCommand(const PlanningBenchOptions& opt) {
  std::ostringstream command;
  command << "restock bench planning --trials " << opt.trials << " --seed " << opt.seed << " --budgets "
          << CommaList(opt.budgets_s) << " --margin " << opt.margin_m << (opt.starting_paths ? "" : " --no-starting-paths")
          << " --planners " << CommaList(opt.planners) << " --scenario " << opt.scenario;
  return command.str();
}

// Every planner on every problem of one drawn scene, the world changed between problems as the
// task changes it; each run logged as it finishes.
std::vector<PlanningRun> SolveTrial(PlanningTrialSetup& drawn, const PlanningBenchOptions& opt, uint64_t seed,
                                    int trial, JsonLines& log) {
  CollisionWorld& world = *drawn.world;
  auto limits = ChainMotionLimits(world.chain(), kTimeToFullSpeedS);
  if (!limits.ok()) throw RestockError(limits.error());
  std::vector<PlanningRun> runs;
  for (const auto& problem : drawn.problems) {
    // The reach keeps off the target as the task planner's does; then it is in the hand.
    if (problem.scenario == 0) world.AddFixture(drawn.target_box);
    if (problem.scenario == 1) world.RemoveFixture(drawn.target_box.name);
    // The retreat leaves from beside the product just placed: it stands where the place put it.
    if (problem.scenario == 4) {
      CollisionShape placed = drawn.task.carried;
      placed.X_FS = ForwardKinematics(world.chain(), drawn.problems[3].goal, drawn.task.carried_frame) * placed.X_FS;
      placed.name = "placed " + drawn.target;
      world.AddFixture(placed);
    }
    for (const auto& name : opt.planners) {
      JointPlannerOptions po;
      po.seed = seed;
      po.budget = {0, opt.budgets_s.back()};  // this benchmark measures success against wall time
      po.stop_at_first_solution = true;
      po.starting_paths = opt.starting_paths;
      po.validity.margin_m = opt.margin_m;
      PlanningRun r = SolveAndJudge(name, problem, world, drawn.task, po, limits.value());
      r.trial = trial;
      log.Append(RunJson(r));
      runs.push_back(r);
    }
  }
  return runs;
}

}  // namespace

void RunPlanningBench(PlanningBenchOptions opt) {
  CheckPlanningOptions(opt);
  const WorldPaths paths = DefaultWorldPaths();
  const std::string command = PlanningCommand(opt);
  std::ostringstream note;
  note << opt.trials << " trials x " << kPlanningScenarioCount
       << " scenarios; every planner, STOMP included, runs once per problem with the largest budget ("
       << opt.budgets_s.back() << " s of wall time for starting paths, planning and smoothing), stops at its "
       << "first solution and is judged valid with the same " << opt.margin_m * 1000 << " mm margin and 5 mrad steps it planned with";
  PrintBenchHeader(std::cout, command, "planners run one at a time on one thread", {note.str()});
  JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
  BenchStore store(opt.out, "bench-planning", command);
  GlContext gl;
  std::vector<PlanningRun> runs;
  int skipped = 0, t = 0;
  const auto t_all = Clock::now();
  // Seeds whose scene has no feasible task are skipped and replaced by the next, so N trials are
  // N solved scenes (up to 3 N seeds). The planner knows the target's pose (this benchmark
  // measures planning, not perception).
  uint64_t seed = opt.seed;
  for (; t < opt.trials && seed < opt.seed + 3 * static_cast<uint64_t>(opt.trials); ++seed) {
    store.Start();
    Scenario s = LoadScenario(opt.scenario, paths.assets_dir);
    OverrideSeed(s, seed);
    SceneCapture capture = CaptureScene(std::move(s), paths, gl);
    std::string why;
    auto drawn = DrawPlanningProblems(*capture.backend, seed, &why);
    if (!drawn) {
      ++skipped;
      std::cerr << "seed " << seed << ": no feasible task, skipped\n" << why;
      continue;
    }
    const std::vector<PlanningRun> trial_runs = SolveTrial(*drawn, opt, seed, t, log);
    std::vector<TrialRow> rows;
    for (const PlanningRun& r : trial_runs) rows.push_back(StoreTrial(r)), runs.push_back(r);
    store.Record(opt.scenario, seed, {{"budget_s", std::to_string(opt.budgets_s.back())}}, rows);
    std::cerr << "trial " << t + 1 << "/" << opt.trials << " (seed " << seed << ", target " << drawn->target << ") done\n";
    ++t;
  }
  if (t < opt.trials)
    std::cerr << "restock: only " << t << " of " << opt.trials << " trials had a feasible task in seeds " << opt.seed
              << ".." << seed - 1 << "\n";
  const double total_s = std::chrono::duration<double>(Clock::now() - t_all).count();

  nlohmann::json out = BenchSummary(command);
  out["trials"] = t;
  out["seeds_skipped"] = skipped;
  out["last_seed"] = seed - 1;
  out["seed"] = opt.seed;
  out["budget_s"] = opt.budgets_s.back();
  out["planning_budget"] = BudgetJson({0, opt.budgets_s.back()});
  out["margin_m"] = opt.margin_m;
  out["starting_paths"] = opt.starting_paths;
  std::cout << "\n";
  MarkdownTable table{{"planner", "success", "time to path median [s]", "time to path p95 [s]", "whole call median [s]",
                       "path length median [rad]", "jerk mean [rad/s^3]", "jerk max [rad/s^3]",
                       "min clearance median [mm]"},
                      {}};
  for (const auto& name : opt.planners) table.rows.push_back(PlannerRow(name, runs, opt.budgets_s, out));
  PrintTable(std::cout, table);
  PrintBudgetTable(opt.planners, opt.budgets_s, out);
  PrintStartingPaths(opt.planners, runs);
  PrintHardProblems(opt.planners, opt.budgets_s, runs, out);
  PrintScenarioTable(opt.planners, out);
  std::cout << "\n" << runs.size() << " runs in " << Fixed(total_s, 0) << " s; " << t << " trials, seeds " << opt.seed
            << ".." << seed - 1 << " (" << skipped << " skipped: no feasible task)\n";
  if (!opt.out.empty()) WritePlanningFiles(opt, runs, out, t, total_s);
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace restock
