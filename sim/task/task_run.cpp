#include "sim/task/task_run.h"

#include <algorithm>
#include <iomanip>
#include <memory>
#include <sstream>

#include "core/common/wall_clock.h"
#include "sim/cell/cell_body.h"
#include "sim/sensors/renderer.h"
#include "sim/task/camera_calibration.h"
#include "sim/task/scene_draw.h"
#include "sim/task/task_stages.h"

namespace restock {
namespace {

// The tray instance of `label` not yet taken.
const ProductPlacement& TrayPlacement(const Scenario& s, const std::string& label, const std::vector<std::string>& taken) {
  for (const auto& p : s.tray)
    if (p.label == label && std::find(taken.begin(), taken.end(), p.instance) == taken.end()) return p;
  ThrowInvalid("target '" + label + "' is not (or no longer) on the tray of scenario '" + s.file + "'");
}

// How a turn ended, for what the run does next.
enum class TurnEnd {
  kBeforeMotion,  // not recognised, no grasp, no plan: nothing moved, so it may be tried again later
  kSafe,          // executed and stopped cleanly with nothing gripped: the next target may go
  kRunOver,       // the link lost, the arm blocked or a product still gripped
};

// One target's turn on the shared world, stage by stage (sim/task/task_stages.h); fills `rec`.
TurnEnd RunTurn(const TurnContext& t, TargetRecord& rec) {
  SyncJudge(t, rec);
  TargetFacts facts;
  const TurnStart start = StartTurn(t, rec);
  const ProductSpec& spec = *start.spec;
  // The cause from the facts gathered.
  auto finish = [&](TurnEnd end) {
    rec.cause = AssignCause(facts);
    return end;
  };
  const Perceived seen = Perceive(t, start, rec, facts);
  if (seen.end == StageEnd::kRunOver) return TurnEnd::kRunOver;
  if (seen.end == StageEnd::kTurnOver) return finish(TurnEnd::kBeforeMotion);
  CollisionWorld collision = MapWorkspace(t, spec, seen, rec);
  const auto plan_t0 = WallClock::now();  // choosing the place is part of the plan's time
  const Place place = ChoosePlace(t, spec, rec, facts);
  const Planned planned = place.end == StageEnd::kNext ? PlanTurn(t, collision, spec, seen.X_BO, place, rec, facts)
                                                       : EndedAt<Planned>(place.end);
  if (planned.end == StageEnd::kRunOver) return TurnEnd::kRunOver;
  rec.times.push_back({"plan", SecondsSince(plan_t0), 0});
  if (planned.end == StageEnd::kTurnOver) return finish(TurnEnd::kBeforeMotion);
  const int body = ProductBody(t.w, rec.instance);
  const std::vector<ProductTruth> before = TrueProductPoses(t.w);  // what else moves is judged against it
  Execute(t, collision, spec, planned, body, before, rec, facts);
  Settle(t, rec);
  Judge(t, body, place, before, rec, facts);
  // Going on is safe after a clean stop with nothing gripped: a grasp lost has left the hand
  // empty, and the next turn perceives and maps the cell afresh wherever the product fell.
  const ExecutionStop stop = rec.execution.stop;
  const bool safe = stop == ExecutionStop::kCompleted || stop == ExecutionStop::kNoContact ||
                    stop == ExecutionStop::kGraspLost;
  return finish(safe ? TurnEnd::kSafe : TurnEnd::kRunOver);
}

// A later attempt's record keeps what the earlier ones cost: their stage times and planning work
// add to its own (a robot waited for them), and their outcomes are listed.
void KeepEarlierAttempt(const TargetRecord& earlier, TargetRecord& rec) {
  rec.earlier_attempts = earlier.earlier_attempts;
  rec.earlier_attempts.push_back({earlier.cause, earlier.message});
  // The scene's reach is the target's at its first turn: a later turn that knocked it off the tray
  // (bench task seed 13848: K's carry threw F to the floor) made no target of the scene unreachable.
  rec.within_reach = earlier.within_reach;
  for (const StageTime& e : earlier.times) {
    auto same = std::find_if(rec.times.begin(), rec.times.end(), [&](const StageTime& t) { return t.stage == e.stage; });
    if (same == rec.times.end()) {
      rec.times.push_back(e);
    } else {
      same->wall_s += e.wall_s;
      same->sim_s += e.sim_s;
    }
  }
  rec.planning.calls += earlier.planning.calls;
  rec.planning.failed += earlier.planning.failed;
  rec.planning.queries += earlier.planning.queries;
  rec.planning.iterations += earlier.planning.iterations;
}

}  // namespace

void RefuseStaleVerdict(TargetRecord& rec) {
  if (rec.stale_judge.empty() || !rec.success()) return;
  rec.cause = FailureCause::kLinkLost;
  rec.message = "not judged: the twin missed a sync (" + rec.stale_judge + ")";
}

namespace {

// The run's options, checked before anything is built; errors name the option.
void CheckTaskOptions(const TaskRunOptions& options) {
  if (Status s = CheckPlannerName(options.planner); !s.ok()) ThrowInvalid("planner: " + s.error().message);
  const std::vector<std::string> controllers = {"slipping", "static", "constant"};
  if (std::find(controllers.begin(), controllers.end(), options.grasp_control) == controllers.end())
    ThrowInvalid("grasp control '" + options.grasp_control + "' is not one of: slipping, static, constant");
  if (std::string problem = options.planning_budget.Problem("planning budget"); !problem.empty()) ThrowInvalid(problem);
  if (options.backend != "sim")
    if (auto url = ParseRemoteUrl(options.backend); !url.ok()) ThrowInvalid(url.error().message);
}

// Each target's label and tray instance, in the order they are tried.
std::vector<std::pair<std::string, std::string>> TargetOrder(const Scenario& s, const std::vector<std::string>& labels) {
  std::vector<std::string> taken;
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& l : labels) {
    const ProductPlacement& p = TrayPlacement(s, l, taken);
    taken.push_back(p.instance);
    order.push_back({l, p.instance});
  }
  return order;
}

// What the link did over the run, for result.json (nothing in-process).
void RecordLink(const RemoteBackend* remote, TaskRunResult& result) {
  if (!remote) return;
  for (const LinkEvent& e : remote->events()) {
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << e.wall_s << " s: " << e.what;
    result.link_events.push_back(line.str());
  }
  result.skipped_ticks = remote->stats().skipped_ticks;
}

}  // namespace

TaskRunResult RunShelfRefill(const TaskRunOptions& options, GlContext& gl, const TaskWatch& watch) {
  CheckTaskOptions(options);
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadReachableScenario(options.scenario, options.seed, paths);
  const std::vector<std::string> labels = options.targets.empty() ? DefaultTargets(scenario) : options.targets;
  const auto order = TargetOrder(scenario, labels);
  TaskRunResult result;
  result.scenario_file = scenario.file;
  result.seed = scenario.seed;
  result.robot_description = scenario.robot.file;
  result.joint_names = scenario.robot.joints;
  // Calibrate the tray camera once, as the robot would before its shift.
  const SceneCalibration calibration = CalibrateScenarioCamera(scenario, 0, paths, gl);
  result.calibration_error_mm = calibration.trans_error_m * 1000;
  result.calibration_error_deg = calibration.rot_error_deg;
  const PipelineConfig config;
  auto library = LibraryFromCatalog(scenario.catalogs.front(), config);
  if (!library.ok()) throw RestockError(library.error());
  auto aligner = MakeOpransac(options.method);
  if (!aligner.ok()) throw RestockError(aligner.error());
  // The body, and the world the judge reads: the served one, or its twin synced at every judged moment.
  CellBody body(options.backend, World::Build(std::move(scenario), paths), gl, CellBody::WithoutTruth::kRefuse);
  World& judged = body.world();
  // Each target's place in the row, planned once in the order tried (the reach check's places).
  std::map<std::string, Expected<Vec3>> places;
  {
    const Scenario& s = judged.scenario();
    std::vector<const ProductSpec*> specs;
    for (const auto& target : order)
      for (const auto& p : s.tray)
        if (p.instance == target.second) specs.push_back(&SpecOf(p, s.catalogs));
    const auto row = RowPlaces(judged, options.board, specs);
    for (size_t k = 0; k < order.size(); ++k) places.emplace(order[k].second, row[k]);
  }
  FaultInjector faults(judged.scenario().faults, judged.scenario().seed, labels.empty() ? "" : labels.front());
  result.randomization = judged.scenario().drawn;
  result.layout_draw = judged.scenario().layout_draw;
  result.rejected_draws = judged.scenario().rejected_draws;
  result.backend = options.backend;
  const TurnContext turn{options, body.robot(), judged, body.sim(), body.sync(), calibration.X_BC, library.value(),
                         *aligner.value(), places, watch, faults};
  if (watch.scene) watch.scene(judged, body.renderer(), "before");
  // Records in the order tried; a target whose turn ended before anything moved waits for a
  // later round, when the products tried since may no longer hide it or crowd its grasp.
  std::vector<size_t> waiting;
  for (const auto& [label, instance] : order) {
    TargetRecord rec;
    rec.label = label;
    rec.instance = instance;
    result.targets.push_back(std::move(rec));
    waiting.push_back(result.targets.size() - 1);
  }
  for (int round = 0; round <= options.retries && !waiting.empty(); ++round) {
    std::vector<size_t> again;
    for (size_t k : waiting) {
      if (round > 0 && !result.stopped_early.empty()) continue;  // its own failure stands
      TargetRecord rec;
      rec.label = result.targets[k].label;
      rec.instance = result.targets[k].instance;
      if (!result.stopped_early.empty()) {
        // Every target the run owed is in the record, so no rate is taken over a shrunk denominator.
        rec.cause = FailureCause::kNotTried;
        rec.message = "not tried: the run stopped " + result.stopped_early;
        rec.within_reach = WithinArmReach(judged, rec.instance);
        result.targets[k] = std::move(rec);
        continue;
      }
      const TurnEnd end = RunTurn(turn, rec);
      RefuseStaleVerdict(rec);
      if (round > 0) KeepEarlierAttempt(result.targets[k], rec);
      result.targets[k] = std::move(rec);
      const TargetRecord& done = result.targets[k];
      if (end == TurnEnd::kBeforeMotion) again.push_back(k);
      if (end == TurnEnd::kRunOver)
        result.stopped_early = "after '" + done.label + "' (" + ToString(done.cause) + "): " + done.message;
    }
    waiting = std::move(again);
  }
  if (watch.scene) {
    (void)body.sync()();  // the picture only: a stale one is still a picture
    watch.scene(judged, body.renderer(), "after");
  }
  RecordLink(body.remote(), result);
  result.faults_fired = faults.fired();
  result.faults_unfired = faults.Unfired();
  return result;
}

}  // namespace restock
