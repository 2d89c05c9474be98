#include "sim/task_run.h"
#include "core/common/wall_clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <memory>

#include "core/perception/opransac.h"
#include "core/perception/recognizer.h"
#include "core/planning/joint_planners.h"
#include "sim/camera_calibration.h"
#include "sim/grasp_trials.h"
#include "sim/ground_truth.h"
#include "core/backend/remote_backend.h"
#include "sim/mujoco_backend.h"
#include "sim/planning_scene.h"
#include "sim/renderer.h"
#include "sim/scene_capture.h"
#include "sim/truth_snapshot.h"

namespace restock {
namespace {

using Clock = WallClock;

int BodyOf(const World& w, const std::string& instance) {
  for (const auto& p : w.ids().products)
    if (p.instance == instance) return p.body;
  ThrowInvalid("no product instance '" + instance + "' in the world");
}

std::vector<std::string> DefaultTargets(const Scenario& s) {
  std::vector<std::string> out;
  for (const auto& p : s.tray)
    if (Graspable(SpecOf(p, s.catalogs))) out.push_back(p.label);
  return out;
}

// The tray instance of `label` not yet taken.
const ProductPlacement& TrayPlacement(const Scenario& s, const std::string& label, const std::vector<std::string>& taken) {
  for (const auto& p : s.tray)
    if (p.label == label && std::find(taken.begin(), taken.end(), p.instance) == taken.end()) return p;
  ThrowInvalid("target '" + label + "' is not (or no longer) on the tray of scenario '" + s.file + "'");
}

// One target's turn on the shared world; fills `rec`. Returns false when the run cannot go on.
struct Turn {
  const TaskRunOptions& options;
  RobotBackend& robot;                // the body: the simulator in-process, or a remote link
  World& w;                           // what the judge reads: the served world, or its synced twin
  MujocoBackend* sim;                 // in-process only: faults and the disconnected settle
  const std::function<Status()>& sync;  // brings `w` to the robot's tick (nothing to do in-process);
                                        // an error: `w` is left at the last tick it saw
  const Pose& X_BC;
  const ModelLibrary& library;
  const Opransac& aligner;
  std::vector<ShelfGap>& placed;  // footprints placed so far on the target board
  const TaskWatch& watch;
  FaultInjector& faults;
};

bool RunTurn(const Turn& t, TargetRecord& rec) {
  // A sync that fails leaves the judge on old state: the turn says so and cannot be a success.
  auto sync = [&] {
    const Status s = t.sync();
    if (!s.ok() && rec.stale_judge.empty()) rec.stale_judge = s.error().message;
  };
  sync();
  World& w = t.w;
  const PipelineConfig config = PipelineConfigForWorld({}, w);
  const ProductSpec& spec = *w.scenario().catalogs.front().Find(rec.label);
  const auto truths = TrueProductPoses(w);
  const auto specs = TrueProductSpecs(w);
  TargetFacts facts;
  rec.within_reach = WithinArmReach(w, rec.instance);
  auto finish = [&](bool safe) {
    rec.cause = AssignCause(facts);
    return safe;
  };
  // Perceive: capture the tray camera, segment, recognise and localise.
  auto t0 = Clock::now();
  double sim0 = t.robot.Now();
  if (t.sim) t.faults.BeforePerceive(*t.sim, rec.label);
  auto frame = t.robot.CaptureDepth(t.robot.Info().cameras.front().name);
  if (!frame.ok()) {
    rec.message = frame.error().message;
    rec.cause = FailureCause::kLinkLost;
    return false;
  }
  auto scene = SegmentScene(frame.value().image, t.X_BC, config);
  Pose X_BO_perceived = Pose::Identity();
  if (scene.ok()) {
    auto r = RecognizeTarget(scene.value(), t.library, rec.label, t.X_BC, t.aligner, config);
    if (!r.ok()) throw RestockError(r.error());
    rec.fitness = r.value().fitness;
    facts.recognized = r.value().recognized;
    if (facts.recognized) {
      X_BO_perceived.matrix() = r.value().X_BO.cast<double>();
      const int inst = ClusterInstance(scene.value().clusters[r.value().cluster], truths, specs);
      facts.right_cluster = inst >= 0 && truths[inst].instance == rec.instance;
      if (facts.right_cluster) {
        rec.perceived_error = ComputePoseError(spec, truths[inst].X_BO, X_BO_perceived);
        facts.localized = Localized(spec, *rec.perceived_error);
      }
    }
  }
  if (!scene.ok()) rec.message = "perception: " + scene.error().message;
  rec.times.push_back({"perceive", SecondsSince(t0), t.robot.Now() - sim0});
  if (!facts.recognized) {
    if (rec.message.empty()) rec.message = "'" + rec.label + "' not recognized (best fitness " + std::to_string(rec.fitness) + ")";
    return finish(true);
  }
  // Map the workspace, leaving the perceived target out.
  t0 = Clock::now();
  CollisionWorld collision = MappedCollisionWorld(w, t.robot, {AroundProduct(spec, X_BO_perceived, kLeftOutPadding)});
  rec.times.push_back({"map", SecondsSince(t0), 0});
  // Plan the five phases to the next place of the row: beside the stock or the last one placed.
  t0 = Clock::now();
  const double radius = spec.FootprintRadius() + kPlaceSideClearance;
  auto place = ShelfPlaceBesideStock(w, t.options.board, radius, kPlaceDepth, t.placed);
  if (!place.ok()) {
    facts.plan_failure = TargetFacts::PlanFailure::kNoPlan;
    rec.message = place.error().message;
    rec.times.push_back({"plan", SecondsSince(t0), 0});
    return finish(true);
  }
  rec.place_point_B = place.value();
  JointPlannerOptions po;
  po.seed = w.scenario().seed;
  po.budget = t.options.planning_budget;
  auto planner = MakeJointPlanner(t.options.planner, collision, po);
  if (!planner.ok()) throw RestockError(planner.error());
  TaskRequest request;
  auto joints = t.robot.ReadJointState();
  if (!joints.ok()) {
    rec.message = joints.error().message;
    rec.cause = FailureCause::kLinkLost;
    return false;
  }
  request.q_start = Eigen::Map<const VecX>(joints.value().position_rad.data(), static_cast<Eigen::Index>(joints.value().position_rad.size()));
  request.product = spec;
  request.X_BO_product = X_BO_perceived;
  request.place_point_B = place.value();
  request.place_approach_B = -Vec3::UnitX();  // into the shelf, which opens towards the robot
  request.tcp_frame = collision.chain().FrameIndex(w.robot().tcp_site).value();
  request.ik_seed = w.scenario().seed;
  // Every planner call's work, for the record.
  const JointPlanner counted = [&](const VecX& a, const VecX& b) {
    auto r = planner.value()(a, b);
    ++rec.planning.calls;
    if (!r.ok()) {
      ++rec.planning.failed;
    } else {
      rec.planning.queries += r.value().queries;
      rec.planning.iterations += r.value().iterations;
    }
    return r;
  };
  auto plan = PlanTask(collision, request, counted);
  Expected<TimedTaskPlan> timed = MakeError(ErrorCode::kNotFound, "no plan");
  if (plan.ok()) {
    auto limits = ChainMotionLimits(collision.chain(), kTimeToFullSpeedS);
    if (!limits.ok()) throw RestockError(limits.error());
    timed = TimeTaskPlan(plan.value(), limits.value());
  }
  if (timed.ok()) {
    std::vector<std::string> names;
    std::vector<double> durations;
    for (size_t p = 0; p < plan.value().phases.size(); ++p) {
      names.push_back(plan.value().phases[p].name);
      durations.push_back(timed.value().phases[p].duration());
    }
    t.faults.PlanTimed(rec.label, names, durations);
  }
  rec.times.push_back({"plan", SecondsSince(t0), 0});
  if (!plan.ok() || !timed.ok()) {
    const Error& e = plan.ok() ? timed.error() : plan.error();
    rec.message = "plan: " + e.message;
    // No grasp: the grasp planner found none that the task can use; any other failure is the plan's.
    facts.plan_failure = e.message.find("grasp planner:") != std::string::npos ? TargetFacts::PlanFailure::kNoGrasp
                                                                               : TargetFacts::PlanFailure::kNoPlan;
    return finish(true);
  }
  // Execute, watching presses and the product's slip in the grasp.
  const int body = BodyOf(w, rec.instance);
  PressRules press_rules;
  press_rules.held_supports = {"tray_deck", "shelf_board_" + std::to_string(t.options.board)};
  std::vector<Pose> others_before;
  for (const ProductTruth& p : TrueProductPoses(w)) others_before.push_back(p.X_BO);
  ExecutorConfig ec;
  ec.reactive = t.options.reactive;
  const std::string controller = t.options.grasp_control == "constant" ? "constant_max" : t.options.grasp_control;
  auto grasp = NamedGraspController(controller, spec.mass_kg, spec.friction, t.robot.Info().gripper_max_force_n);
  if (!grasp.ok()) throw RestockError(grasp.error());
  ec.grasp = grasp.value();
  const SlipCriteria slip_bound;  // the judge's, so a press after a judged slip is the slip's
  bool lifted = false, released = false;
  Pose X_TO_lift = Pose::Identity();
  auto cycle = [&](const ExecutionSample& s) {
    sync();
    const Pose X_TO = SitePose(w, w.ids().tcp_site).inverse() * BodyPose(w, body);
    if (!lifted && s.action == "move" && s.phase == 2) {
      lifted = true;
      X_TO_lift = X_TO;
    }
    if (lifted && !released) {
      if (s.action == "release") {
        released = true;
      } else {
        rec.slip_mm = std::max(rec.slip_mm, 1000 * (X_TO.inverse().translation() - X_TO_lift.inverse().translation()).norm());
        rec.slip_deg = std::max(rec.slip_deg, Eigen::AngleAxisd(X_TO.linear() * X_TO_lift.linear().transpose()).angle() * 180 / M_PI);
      }
    }
    // The product's own presses count while the hand holds it as it took it: once it has slipped
    // beyond the slip bounds or left the pads, what it hits is the slip's or the drop's doing (the
    // cause met first), not a collision of the arm's motion.
    const bool held = std::max(s.normal_n[0], s.normal_n[1]) > ec.contact_force_n &&
                      rec.slip_mm <= 1000 * slip_bound.slip_m && rec.slip_deg <= slip_bound.slip_deg;
    const Press p = LargestPress(w, held ? body : -1, press_rules);
    if (p.force_n > rec.peak_press.force_n) rec.peak_press = p;
    if (t.sim) t.faults.AfterCycle(*t.sim, rec.label, plan.value().phases[s.phase].name, t.robot.Now(), body);
    if (t.watch.cycle) t.watch.cycle(w, rec, s);
  };
  t0 = Clock::now();
  sim0 = t.robot.Now();
  rec.execution = ExecuteTaskPlan(t.robot, collision.chain(), plan.value(), timed.value(), ec, cycle);
  rec.times.push_back({"execute", SecondsSince(t0), t.robot.Now() - sim0});
  facts.executed = true;
  facts.stop = rec.execution.stop;
  facts.timed_out = rec.execution.duration_s > t.options.turn_budget_s;
  if (rec.execution.stop != ExecutionStop::kCompleted) rec.message = rec.execution.message;
  // Settle, then judge where the product stands and what else moved.
  t0 = Clock::now();
  sim0 = t.robot.Now();
  const bool link_ok = rec.execution.stop != ExecutionStop::kLinkLost;
  for (int k = 0; link_ok && k < static_cast<int>(t.options.settle_s / t.robot.Info().command_period_s); ++k)
    if (!t.robot.WaitForNextCycle().ok()) break;
  if (!link_ok && t.sim) t.sim->RunDisconnected(t.options.settle_s);  // the robot's controller holds the arm
  rec.times.push_back({"settle", SecondsSince(t0), t.robot.Now() - sim0});
  sync();
  PlacementFacts pf;
  pf.X_BO = BodyPose(w, body);
  pf.target_B = place.value();
  pf.board_top_z = w.layout().shelf_board_z[t.options.board];
  const auto after = TrueProductPoses(w);
  for (size_t i = 0; i < after.size(); ++i)
    if (after[i].instance != rec.instance)
      pf.others.push_back({after[i].instance, (after[i].X_BO.translation() - others_before[i].translation()).norm()});
  pf.peak_press_n = rec.peak_press.force_n;
  rec.verdict = JudgePlacement(pf);
  if (rec.message.empty() && !rec.verdict.success) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(1) << "placement fails '" << rec.verdict.failed << "': "
      << 1000 * rec.verdict.position_error_m << " mm from the target, tilted " << rec.verdict.tilt_deg << " deg, "
      << 1000 * rec.verdict.height_above_board_m << " mm above the board; moved " << rec.slip_mm << " mm / "
      << rec.slip_deg << " deg in the grasp";
    rec.message = m.str();
  }
  facts.verdict = rec.verdict;
  facts.peak_press_n = rec.peak_press.force_n;
  facts.slip_m = rec.slip_mm / 1000;
  facts.slip_deg = rec.slip_deg;
  if (rec.execution.stop == ExecutionStop::kCompleted) t.placed.push_back({place.value().y() - radius, place.value().y() + radius});
  // Going on is safe after a clean stop with nothing gripped.
  const bool safe = rec.execution.stop == ExecutionStop::kCompleted || rec.execution.stop == ExecutionStop::kNoContact;
  return finish(safe);
}

}  // namespace

std::unique_ptr<RemoteBackend> ConnectRemoteCell(const std::string& url, const World& twin) {
  auto options = ParseRemoteUrl(url);
  if (!options.ok()) ThrowInvalid(options.error().message);
  if (!twin.scenario().faults.empty())
    ThrowInvalid("scenario '" + twin.scenario().file + "': its faults act on a simulator in this process; over '" + url +
                 "' inject faults on the link instead (docs/backend.md)");
  auto link = RemoteBackend::Connect(options.value());
  if (!link.ok()) throw RestockError(MakeError(link.error().code, "backend " + url + ": " + link.error().message));
  return std::move(link).value();
}

Status SyncTwin(RemoteBackend& cell, World& twin, const std::string& url) {
  auto state = cell.SimulatorState(cell.Now(), 2 * cell.Info().command_period_s);
  if (!state) return MakeError(ErrorCode::kNotFound, "backend " + url + " sends no simulator state (SIM_STATE)");
  if (Status s = ApplyTruth(*state, twin); !s.ok()) return MakeError(s.error().code, "backend " + url + ": " + s.error().message);
  return Status::Ok();
}

void RefuseStaleVerdict(TargetRecord& rec) {
  if (rec.stale_judge.empty() || !rec.success()) return;
  rec.cause = FailureCause::kLinkLost;
  rec.message = "not judged: the twin missed a sync (" + rec.stale_judge + ")";
}

TaskRunResult RunShelfRefill(const TaskRunOptions& options, GlContext& gl, const TaskWatch& watch) {
  if (Status s = CheckPlannerName(options.planner); !s.ok()) ThrowInvalid("planner: " + s.error().message);
  const std::vector<std::string> controllers = {"slipping", "static", "constant"};
  if (std::find(controllers.begin(), controllers.end(), options.grasp_control) == controllers.end())
    ThrowInvalid("grasp control '" + options.grasp_control + "' is not one of: slipping, static, constant");
  if (std::string problem = options.planning_budget.Problem("planning budget"); !problem.empty()) ThrowInvalid(problem);
  if (options.backend != "sim")
    if (auto url = ParseRemoteUrl(options.backend); !url.ok()) ThrowInvalid(url.error().message);
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadScenario(options.scenario, paths.assets_dir);
  if (options.seed) OverrideSeed(scenario, *options.seed);
  const std::vector<std::string> labels = options.targets.empty() ? DefaultTargets(scenario) : options.targets;
  std::vector<std::string> taken;
  std::vector<std::pair<std::string, std::string>> order;  // label, instance
  for (const auto& l : labels) {
    const ProductPlacement& p = TrayPlacement(scenario, l, taken);
    taken.push_back(p.instance);
    order.push_back({l, p.instance});
  }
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
  auto world = World::Build(std::move(scenario), paths);
  // The body: the simulator in this process, or a cell over its links with a twin of its world
  // that every judged moment is synced to (sim/truth_snapshot.h).
  std::unique_ptr<MujocoBackend> sim;
  std::unique_ptr<RemoteBackend> remote;
  std::unique_ptr<World> twin;
  std::unique_ptr<Renderer> twin_renderer;
  RobotBackend* robot = nullptr;
  World* judged = nullptr;
  std::function<Status()> sync = [] { return Status::Ok(); };
  bool synced_once = false;
  if (options.backend == "sim") {
    world->Settle(kSceneSettleS);
    sim = std::make_unique<MujocoBackend>(std::move(world), &gl);
    robot = sim.get();
    judged = &sim->mutable_world();
  } else {
    remote = ConnectRemoteCell(options.backend, *world);
    twin = std::move(world);
    robot = remote.get();
    judged = twin.get();
    sync = [&] {
      const Status s = SyncTwin(*remote, *twin, options.backend);
      if (s.ok()) {
        synced_once = true;
      } else if (!synced_once) {
        if (s.error().code == ErrorCode::kNotFound)
          ThrowInvalid(s.error().message + ": a real cell's run cannot be judged from ground truth (docs/backend.md)");
        throw RestockError(s.error());
      }
      // Later, a lost or late link leaves the judge with the last tick it saw: the turn records it.
      return s;
    };
    (void)sync();
  }
  auto renderer = [&]() -> Renderer* {
    if (sim) return sim->renderer();
    if (!twin_renderer) twin_renderer = std::make_unique<Renderer>(gl, *twin);
    return twin_renderer.get();
  };
  std::vector<ShelfGap> placed;
  FaultInjector faults(judged->scenario().faults, judged->scenario().seed, labels.empty() ? "" : labels.front());
  result.randomization = judged->scenario().drawn;
  result.backend = options.backend;
  const Turn turn{options, *robot, *judged, sim.get(), sync, calibration.X_BC, library.value(), *aligner.value(), placed, watch, faults};
  if (watch.scene) watch.scene(*judged, renderer(), "before");
  for (const auto& [label, instance] : order) {
    TargetRecord rec;
    rec.label = label;
    rec.instance = instance;
    const bool go_on = RunTurn(turn, rec);
    RefuseStaleVerdict(rec);
    result.targets.push_back(std::move(rec));
    if (!go_on) {
      result.stopped_early = "after '" + label + "' (" + ToString(result.targets.back().cause) + "): " +
                             result.targets.back().message;
      break;
    }
  }
  if (watch.scene) {
    (void)sync();  // the picture only: a stale one is still a picture
    watch.scene(*judged, renderer(), "after");
  }
  if (remote) {
    for (const LinkEvent& e : remote->events()) {
      std::ostringstream line;
      line << std::fixed << std::setprecision(3) << e.wall_s << " s: " << e.what;
      result.link_events.push_back(line.str());
    }
    result.skipped_ticks = remote->stats().skipped_ticks;
  }
  result.faults_fired = faults.fired();
  result.faults_unfired = faults.Unfired();
  return result;
}

}  // namespace restock
