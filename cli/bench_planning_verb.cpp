// `restock bench planning`: the paper's Figure 17a for our world. Five motion problems typical of
// the task (reaching into the tray among products, lifting, entering the shelf opening between
// stocked products, placing close to them, retreating), drawn anew in every trial, each solved by
// STOMP and the eleven OMPL planners on the same collision world (fixtures and the workspace
// camera's OctoMap), every answer re-checked densely.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <random>
#include <unistd.h>

#include "batch/result_json.h"
#include "sim/task/planning_setup.h"
#include "cli/bench_context.h"
#include "cli/bench_store.h"
#include "cli/verbs.h"
#include "core/common/statistics.h"
#include "core/kinematics/inverse_kinematics.h"
#include "core/viz/charts.h"
#include "sim/scenario/repository_root.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/planning_scene.h"

namespace restock {
namespace {

using Clock = std::chrono::steady_clock;

struct PlanningBenchOptions {
  int trials = 50;  // as the paper
  uint64_t seed = 1;
  std::string scenario;
  std::vector<std::string> planners;  // default: all
  std::vector<double> budgets_s = {0.1, 0.25, 0.5, 1, 2, 5};  // each run gets the largest
  double margin_m = PathValidity{}.margin_m;
  bool starting_paths = true;
  std::string json;
  std::string out;
};

const char* const kScenarios[] = {"reach into tray", "lift", "enter shelf", "place near stock", "retreat"};
constexpr int kScenarioCount = 5;
constexpr double kLiftHeight = 0.20;  // ours: "lifting" raises the product 20 cm off the tray

// One motion problem of a trial: endpoints and whether the product is held.
struct Problem {
  int scenario = 0;
  VecX start, goal;
  bool carrying = false;
};

// One planner's answer to one problem.
struct PlanningRun {
  std::string planner;
  int trial = 0, scenario = 0;
  bool solved = false;  // the planner returned a path
  bool valid = false;   // and the judge finds it valid
  double time_s = 0;    // the whole call: starting paths, planning, smoothing
  double solved_s = 0;  // when the planner had its path, before smoothing
  double length_rad = 0, jerk_mean = 0, jerk_max = 0, clearance_m = 0;
  std::string starting_path;  // the starting path the answer came from ("": an OMPL planner's own)
  int iterations = 0;         // STOMP's
  bool optimised = false;     // STOMP changed its starting path
  std::string error;
};

nlohmann::json RunJson(const PlanningRun& r) {
  return {{"planner", r.planner}, {"trial", r.trial}, {"scenario", kScenarios[r.scenario]}, {"solved", r.solved},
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
  row.target = kScenarios[r.scenario];
  row.planner = r.planner;
  row.success = r.valid;
  row.cause = r.valid ? "" : r.solved ? "invalid_path" : "no_path";
  row.wall_s = r.time_s;
  row.metrics = MetricsText({{"path_length_rad", r.length_rad}, {"jerk_mean", r.jerk_mean},
                             {"min_clearance_m", r.clearance_m}});
  return row;
}

// Stocked products' gaps on board 1; the place goes next to a neighbour, 2 cm from it.
std::optional<double> PlaceNextToStock(const World& world, double radius, std::mt19937_64& rng) {
  auto gaps = FreeShelfGaps(world, 1);
  if (!gaps.ok()) return std::nullopt;
  std::vector<double> spots;
  for (const auto& g : gaps.value()) {
    if (g.width() < 2 * (radius + kPlaceSideClearance)) continue;
    const double lo = g.y_min + radius + kPlaceSideClearance, hi = g.y_max - radius - kPlaceSideClearance;
    if (std::fabs(lo) < 0.35) spots.push_back(lo);  // ours: |y| < 0.35 m stays within the arm's reach
    if (std::fabs(hi) < 0.35) spots.push_back(hi);
  }
  if (spots.empty()) return std::nullopt;
  return spots[std::uniform_int_distribution<size_t>(0, spots.size() - 1)(rng)];
}

// The five problems of one scene, from the key configurations of a task that moves one tray
// product to the shelf. Returns nothing when no tray product has a feasible task here.
struct TrialSetup {
  std::vector<Problem> problems;
  std::string target;
  TaskKeyframes task;
  CollisionShape target_box;            // its box where it stands, an obstacle for the reach
  std::optional<CollisionWorld> world;  // mapped with the target cut out
};
std::optional<TrialSetup> DrawProblems(MujocoBackend& backend, uint64_t seed, std::string* why) {
  const World& w = backend.world();
  const auto truths = TrueProductPoses(w);
  std::mt19937_64 rng(seed);
  std::vector<size_t> order(w.scenario().tray.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (size_t i : order) {
    const ProductPlacement& p = w.scenario().tray[i];
    if (p.role != "tray") continue;
    const ProductSpec& spec = SpecOf(p, w.scenario().catalogs);
    const auto y = PlaceNextToStock(w, spec.FootprintRadius(), rng);
    if (!y) continue;
    auto place = ShelfPlacePoint(w, 1, spec.FootprintRadius() + 0.005, *y, kPlaceDepth);
    if (!place.ok()) continue;
    CollisionWorld world = MappedCollisionWorld(backend, {AroundProduct(spec, truths[i].X_BO, kLeftOutPadding)});
    const SerialChain& chain = world.chain();
    TaskRequest req;
    req.q_start = ArmJoints(w);
    req.product = spec;
    req.X_BO_product = truths[i].X_BO;
    req.place_point_B = place.value();
    req.ik_seed = seed;
    auto task = PlanTaskKeyframes(world, req);
    if (!task.ok()) {
      *why += p.label + ": " + task.error().message + "\n";
      continue;
    }
    const TaskKeyframes& t = task.value();
    const VecX q_pre = t.approach.front(), q_grasp = t.approach.back();
    const VecX q_preplace = t.release.front(), q_place = t.release.back();  // next to the stock
    const VecX q_retreat = t.retreat.back();  // backed out of the shelf, gripper open
    // The lift's goal: the grasp pose 20 cm higher, product held.
    world.Attach(t.carried, t.carried_frame);
    Pose X_up = ForwardKinematics(chain, q_grasp, t.carried_frame);
    X_up.translation().z() += kLiftHeight;
    IkOptions o;
    o.type = IkSolveType::kDistance;
    auto up = SolveIk(chain, t.carried_frame, X_up, q_grasp, o);
    const bool up_ok = up.ok() && !world.Check(up.value().q).colliding;
    world.Detach();
    if (!up_ok) {
      *why += p.label + ": the lifted pose is out of reach or collides\n";
      continue;
    }
    TrialSetup s;
    s.target = p.label;
    s.task = t;
    s.target_box = TargetObstacle(req);
    s.world.emplace(std::move(world));
    s.problems = {{0, req.q_start, q_pre, false},
                  {1, q_grasp, up.value().q, true},
                  {2, up.value().q, q_preplace, true},
                  {3, q_preplace, q_place, true},
                  {4, q_retreat, req.q_start, false}};
    return s;
  }
  return std::nullopt;
}

// Solves one problem with one planner and judges the answer with the validity every planner
// planned with (the same margin, limits and step), whatever the planner claims.
PlanningRun Solve(const std::string& name, const Problem& problem, CollisionWorld& world, const TaskKeyframes& task,
          const JointPlannerOptions& options, const MotionLimits& limits) {
  PlanningRun run;
  run.planner = name;
  run.scenario = problem.scenario;
  if (problem.carrying) world.Attach(task.carried, task.carried_frame);
  auto planner = MakeJointPlanner(name, world, options);
  if (!planner.ok()) throw RestockError(planner.error());
  const auto t0 = Clock::now();
  auto plan = planner.value()(problem.start, problem.goal);
  run.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!plan.ok()) {
    run.error = plan.error().message;
  } else {
    run.solved = true;
    run.solved_s = plan.value().solved_s;
    run.starting_path = plan.value().starting_path;
    run.iterations = plan.value().iterations;
    run.optimised = plan.value().optimised;
    const auto& q = plan.value().waypoints;
    auto judge = MakeStateTest(world, options.validity, problem.start, problem.goal);
    if (!judge.ok()) throw RestockError(judge.error());
    const bool ends = (q.front() - problem.start).norm() < 1e-9 && (q.back() - problem.goal).norm() < 1e-9;
    run.valid = ends && PathPasses(q, options.validity.step_rad, judge.value());
    run.clearance_m = MinClearanceAlong(q, [&](const VecX& x) { return world.Clearance(x, 0.25).clearance_m; },
                                      options.validity.step_rad);
    if (!run.valid) run.error = ends ? "the judge finds the path invalid" : "the path does not join the start and goal";
    run.length_rad = JointPathLength(q);
    auto fit = FitQuintic(q, limits);
    if (fit.ok()) {
      const JerkStats j = MeasureJerk(fit.value());
      run.jerk_mean = j.mean;
      run.jerk_max = j.max;
    }
  }
  world.Detach();
  return run;
}

// OMPL's benchmark log (ompl::tools::Benchmark::saveResultsToStream, OMPL 1.5), so that
// ompl_benchmark_statistics.py and Planner Arena read our runs.
void WriteOmplLog(const std::string& path, const std::vector<std::string>& planners, const std::vector<PlanningRun>& runs,
                  const PlanningBenchOptions& opt, double total_s) {
  std::ofstream f(path);
  if (!f) ThrowInvalid("cannot write '" + path + "'");
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  f << "OMPL version " << OmplVersion() << "\nExperiment restock_planning\nRunning on " << host << "\nStarting at " << date << "\n";
  const size_t per_planner = planners.empty() ? 0 : runs.size() / planners.size();
  f << "<<<|\nrestock bench planning: " << per_planner / kScenarioCount << " trials x " << kScenarioCount
    << " scenarios, scenario file " << opt.scenario << "\n|>>>\n<<<|\n|>>>\n";
  // No run has a memory limit of its own: the machine's physical memory is the one that holds.
  const double machine_mb = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
  f << opt.seed << " is the random seed\n" << opt.budgets_s.back() << " seconds per run\n"
    << static_cast<long>(machine_mb) << " MB per run\n";
  f << per_planner << " runs per planner\n" << total_s << " seconds spent to collect the data\n";
  f << "1 enum type\nstatus|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
       "Approximate solution|Exact solution|Crash|Abort|Infeasible\n";
  f << planners.size() << " planners\n";
  for (const auto& name : planners) {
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
}

// "0.1", "0.25", "1", "5": the JSON key of a budget.
std::string BudgetKey(double budget_s) {
  std::ostringstream k;
  k << budget_s;
  return k.str();
}

// Success against budget, one row per planner (the curves of OMPL's Planner Arena, as a table).
void PrintBudgetTable(const std::vector<std::string>& planners, const std::vector<double>& budgets,
                      const nlohmann::json& out) {
  std::cout << "\nsuccess within a wall-time budget:\n| planner |";
  for (double b : budgets) std::cout << " " << BudgetKey(b) << " s |";
  std::cout << "\n|---|";
  for (size_t i = 0; i < budgets.size(); ++i) std::cout << "---|";
  std::cout << "\n";
  for (const auto& name : planners) {
    std::cout << "| " << name << " |";
    for (double b : budgets)
      std::cout << " " << std::setprecision(1)
                << 100 * out["planners"][name]["success_at_s"][BudgetKey(b)].get<double>() << "% |";
    std::cout << "\n";
  }
}

// Where the answers came from: each starting path's share of the valid answers, and STOMP's work.
void PrintStartingPaths(const std::vector<std::string>& planners, const std::vector<PlanningRun>& runs) {
  std::cout << "\nstarting paths of the valid answers (\"own\": the OMPL planner's own path):\n"
               "| planner | answers | from | optimised | iterations median |\n|---|---|---|---|---|\n";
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
    std::cout << "| " << name << " | " << answers << " | " << list << " | " << optimised << " | "
              << std::setprecision(0) << Summarize(iterations).median << " |\n";
  }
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
  std::cout << "\nproblems no starting path solves (each planner on its own):\n| planner | problems |";
  for (double b : budgets) std::cout << " " << BudgetKey(b) << " s |";
  std::cout << " time to path median [s] | jerk mean [rad/s^3] |\n|---|---|";
  for (size_t i = 0; i < budgets.size(); ++i) std::cout << "---|";
  std::cout << "---|---|\n";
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
    std::cout << "| " << name << " | " << n << " |";
    for (size_t i = 0; i < budgets.size(); ++i) {
      const double rate = n ? double(ok[i]) / n : 0.0;
      out["planners"][name]["hard_success_at_s"][BudgetKey(budgets[i])] = rate;
      std::cout << " " << std::setprecision(1) << 100 * rate << "% |";
    }
    out["planners"][name]["hard_problems"] = n;
    out["planners"][name]["hard_jerk_mean"] = Summarize(jerk).mean;
    std::cout << " " << std::setprecision(3) << Summarize(times).median << " | " << std::setprecision(1)
              << Summarize(jerk).mean << " |\n";
  }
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

void RunPlanningBench(PlanningBenchOptions opt) {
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
  const WorldPaths paths = DefaultWorldPaths();
  std::ofstream log;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    log.open(opt.out + "/runs.jsonl");  // every run as it finishes: a kill loses nothing done
  }
  std::ostringstream command;
  command << "restock bench planning --trials " << opt.trials << " --seed " << opt.seed << " --budgets ";
  for (size_t i = 0; i < opt.budgets_s.size(); ++i) command << (i ? "," : "") << opt.budgets_s[i];
  command << " --margin " << opt.margin_m << (opt.starting_paths ? "" : " --no-starting-paths") << " --planners ";
  for (size_t i = 0; i < opt.planners.size(); ++i) command << (i ? "," : "") << opt.planners[i];
  command << " --scenario " << opt.scenario;
  std::cout << "# " << command.str() << "\n# " << opt.trials << " trials x " << kScenarioCount
            << " scenarios; every planner, STOMP included, runs once per problem with the largest budget ("
            << opt.budgets_s.back() << " s of wall time for starting paths, planning and smoothing), stops at its "
               "first solution and is judged valid with the same " << opt.margin_m * 1000
            << " mm margin and 5 mrad steps it planned with\n# " << MachineLine()
            << "; planners run one at a time on one thread\n";
  BenchStore store(opt.out, "bench-planning", command.str());
  GlContext gl;
  std::vector<PlanningRun> runs;
  int skipped = 0;
  const auto t_all = Clock::now();
  // Seeds whose scene has no feasible task are skipped and replaced by the next, so N trials are
  // N solved scenes (up to 3 N seeds).
  int t = 0;
  uint64_t seed = opt.seed;
  for (; t < opt.trials && seed < opt.seed + 3 * static_cast<uint64_t>(opt.trials); ++seed) {
    store.Start();
    std::vector<TrialRow> trial_rows;
    Scenario s = LoadScenario(opt.scenario, paths.assets_dir);
    OverrideSeed(s, seed);
    SceneCapture capture = CaptureScene(std::move(s), paths, gl);
    MujocoBackend& backend = *capture.backend;
    // The planner knows the target's pose (this benchmark measures planning, not perception).
    std::string why;
    auto drawn = DrawProblems(backend, seed, &why);
    if (!drawn) {
      ++skipped;
      std::cerr << "seed " << seed << ": no feasible task, skipped\n" << why;
      continue;
    }
    CollisionWorld& world = *drawn->world;
    auto limits = ChainMotionLimits(world.chain(), kTimeToFullSpeedS);
    if (!limits.ok()) throw RestockError(limits.error());
    // The retreat leaves from beside the product just placed: it stands where the place put it.
    for (const auto& problem : drawn->problems) {
      // The reach keeps off the target as the task planner's does; then it is in the hand.
      if (problem.scenario == 0) world.AddFixture(drawn->target_box);
      if (problem.scenario == 1) world.RemoveFixture(drawn->target_box.name);
      if (problem.scenario == 4) {
        CollisionShape placed = drawn->task.carried;
        placed.X_FS = ForwardKinematics(world.chain(), drawn->problems[3].goal, drawn->task.carried_frame) * placed.X_FS;
        placed.name = "placed " + drawn->target;
        world.AddFixture(placed);
      }
      for (const auto& name : opt.planners) {
        JointPlannerOptions po;
        po.seed = seed;
        po.budget = {0, opt.budgets_s.back()};  // this benchmark measures success against wall time
        po.stop_at_first_solution = true;
        po.starting_paths = opt.starting_paths;
        po.validity.margin_m = opt.margin_m;
        PlanningRun r = Solve(name, problem, world, drawn->task, po, limits.value());
        r.trial = t;
        if (log.is_open()) log << RunJson(r).dump() << std::endl;
        trial_rows.push_back(StoreTrial(r));
        runs.push_back(r);
      }
    }
    store.Record(opt.scenario, seed, {{"budget_s", std::to_string(opt.budgets_s.back())}}, trial_rows);
    std::cerr << "trial " << t + 1 << "/" << opt.trials << " (seed " << seed << ", target " << drawn->target
              << ") done\n";
    ++t;
  }
  if (t < opt.trials)
    std::cerr << "restock: only " << t << " of " << opt.trials << " trials had a feasible task in seeds " << opt.seed
              << ".." << seed - 1 << "\n";
  const double total_s = std::chrono::duration<double>(Clock::now() - t_all).count();

  // The table: per planner over every problem, then success per scenario.
  nlohmann::json out;
  out["machine"] = MachineLine();
  out["trials"] = t;
  out["seeds_skipped"] = skipped;
  out["last_seed"] = seed - 1;
  out["seed"] = opt.seed;
  out["budget_s"] = opt.budgets_s.back();
  out["planning_budget"] = BudgetJson({0, opt.budgets_s.back()});
  out["margin_m"] = opt.margin_m;
  out["starting_paths"] = opt.starting_paths;
  out["command"] = command.str();
  std::cout << "\n| planner | success | time to path median [s] | time to path p95 [s] | whole call median [s] | "
               "path length median [rad] | jerk mean [rad/s^3] | jerk max [rad/s^3] | min clearance median [mm] |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> rates;
  for (const auto& name : opt.planners) {
    std::vector<double> times, path_times, lengths, jerk_mean, jerk_max, clearance;
    int valid = 0, n = 0;
    for (const auto& r : runs) {
      if (r.planner != name) continue;
      ++n;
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
    rates.push_back(100 * rate);
    const Summary t = Summarize(times), tp = Summarize(path_times), l = Summarize(lengths), jm = Summarize(jerk_mean),
                  jx = Summarize(jerk_max), c = Summarize(clearance);
    std::cout << std::fixed << "| " << name << " | " << std::setprecision(1) << 100 * rate << "% | "
              << std::setprecision(3) << tp.median << " | " << tp.p95 << " | " << t.median << " | " << l.median << " | "
              << std::setprecision(1) << jm.mean << " | " << jx.max << " | " << c.median * 1000 << " |\n";
    nlohmann::json per_scenario;
    for (int k = 0; k < kScenarioCount; ++k) {
      int ok = 0, m = 0;
      for (const auto& r : runs)
        if (r.planner == name && r.scenario == k) ++m, ok += r.valid;
      per_scenario[kScenarios[k]] = m ? double(ok) / m : 0.0;
    }
    out["planners"][name] = {{"success_rate", rate}, {"runs", n}, {"time_s_median", t.median},
                             {"time_s_p95", t.p95}, {"path_time_s_median", tp.median}, {"path_time_s_p95", tp.p95},
                             {"path_length_median", l.median},
                             {"jerk_mean", jm.mean}, {"jerk_max", jx.max},
                             {"min_clearance_m_median", c.median}, {"success_by_scenario", per_scenario}};
    for (double budget : opt.budgets_s) {
      int ok = 0;
      for (const auto& r : runs) ok += r.planner == name && SolvedWithin(r, budget);
      out["planners"][name]["success_at_s"][BudgetKey(budget)] = n ? double(ok) / n : 0.0;
    }
  }
  PrintBudgetTable(opt.planners, opt.budgets_s, out);
  PrintStartingPaths(opt.planners, runs);
  PrintHardProblems(opt.planners, opt.budgets_s, runs, out);
  std::cout << "\nsuccess by scenario:\n| planner |";
  for (const char* s : kScenarios) std::cout << " " << s << " |";
  std::cout << "\n|---|---|---|---|---|---|\n";
  for (const auto& name : opt.planners) {
    std::cout << "| " << name << " |";
    for (const char* s : kScenarios)
      std::cout << " " << std::setprecision(0) << 100 * out["planners"][name]["success_by_scenario"][s].get<double>()
                << "% |";
    std::cout << "\n";
  }
  std::cout << "\n" << runs.size() << " runs in " << std::setprecision(0) << total_s << " s; " << t << " trials, seeds "
            << opt.seed << ".." << seed - 1 << " (" << skipped << " skipped: no feasible task)\n";
  if (!opt.out.empty()) {
    if (Status c = WritePng(BudgetChart(opt.planners, opt.budgets_s, out, t), opt.out + "/success_vs_budget.png");
        !c.ok())
      throw RestockError(c.error());
    const Status st = WritePng(BarChart(opt.planners, rates, "planning success over five scenarios (" +
                                                                 std::to_string(t) + " trials)",
                                        "success [%]", 100),
                               opt.out + "/success_rates.png");
    if (!st.ok()) throw RestockError(st.error());
    WriteOmplLog(opt.out + "/ompl_benchmark.log", opt.planners, runs, opt, total_s);
  }
  if (!opt.json.empty()) WriteResultJson(opt.json, out);
}

}  // namespace

void AddBenchPlanningVerb(CLI::App* bench) {
  auto opt = std::make_shared<PlanningBenchOptions>();
  auto* verb = bench->add_subcommand("planning", "Planner success, time, path length, smoothness and clearance on "
                                                 "five task scenarios (paper, Figure 17a)");
  verb->add_option("--trials", opt->trials, "Trials per scenario (default 50, as the paper)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First scene seed (default 1); seeds whose scene has no feasible task are skipped");
  AddThreadsOption(verb);
  verb->add_option("--scenario", opt->scenario, "Scene template (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--planners", opt->planners, "Planners to run (default: STOMP and the eleven OMPL planners)")
      ->delimiter(',');
  verb->add_option("--budgets", opt->budgets_s,
                   "Wall-time budgets [s] success is reported at (default 0.1,0.25,0.5,1,2,5); every planner runs "
                   "with the largest")
      ->delimiter(',');
  verb->add_option("--margin", opt->margin_m, "Clearance every planner's states keep and the judge asks [m] (default 0.005)");
  verb->add_flag("--no-starting-paths{false}", opt->starting_paths,
                 "Only the straight joint line (STOMP's own initial trajectory) as a starting path, for every planner");
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, success_rates.png and ompl_benchmark.log");
  verb->callback([opt] { RunPlanningBench(*opt); });
}

}  // namespace restock
