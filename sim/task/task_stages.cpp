#include "sim/task/task_stages.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "core/common/wall_clock.h"
#include "core/planning/joint_planners.h"
#include "sim/task/scene_capture.h"
#include "sim/judge/scoring.h"

namespace restock {

void SyncJudge(const TurnContext& t, TargetRecord& rec) {
  const Status s = t.sync();
  if (!s.ok() && rec.stale_judge.empty()) rec.stale_judge = s.error().message;
}

TurnStart StartTurn(const TurnContext& t, TargetRecord& rec) {
  TurnStart start;
  start.spec = t.w.scenario().catalogs.front().Find(rec.label);
  start.truths = TrueProductPoses(t.w);
  start.specs = TrueProductSpecs(t.w);
  rec.within_reach = WithinArmReach(t.w, rec.instance);
  return start;
}

Perceived Perceive(const TurnContext& t, const TurnStart& start, TargetRecord& rec, TargetFacts& facts) {
  const PipelineConfig config = PipelineConfigForWorld({}, t.w);
  const auto t0 = WallClock::now();
  const double sim0 = t.robot.Now();
  if (t.sim) t.faults.BeforePerceive(*t.sim, rec.label);
  auto frame = t.robot.CaptureDepth(t.robot.Info().cameras.front().name);
  if (!frame.ok()) {
    rec.message = frame.error().message;
    rec.cause = FailureCause::kLinkLost;
    return EndedAt<Perceived>(StageEnd::kRunOver);
  }
  Perceived seen;
  auto scene = SegmentScene(frame.value().image, t.X_BC, config);
  if (scene.ok()) {
    seen.tray_products = TrayProductsScan(scene.value(), t.X_BC);
    auto r = RecognizeTarget(scene.value(), t.library, rec.label, t.X_BC, t.aligner, config);
    if (!r.ok()) throw RestockError(r.error());
    rec.fitness = r.value().fitness;
    facts.recognized = r.value().recognized;
    if (facts.recognized) {
      seen.X_BO.matrix() = r.value().X_BO.cast<double>();
      // Scored against the truth: the judge's facts, never the robot's.
      const int inst = ClusterInstance(scene.value().clusters[r.value().cluster], start.truths, start.specs);
      facts.right_cluster = inst >= 0 && start.truths[inst].instance == rec.instance;
      if (facts.right_cluster) {
        rec.perceived_error = ComputePoseError(*start.spec, start.truths[inst].X_BO, seen.X_BO);
        facts.localized = Localized(*start.spec, *rec.perceived_error);
      }
    }
  }
  if (!scene.ok()) rec.message = "perception: " + scene.error().message;
  rec.times.push_back({"perceive", SecondsSince(t0), t.robot.Now() - sim0});
  if (!facts.recognized) {
    if (rec.message.empty()) rec.message = "'" + rec.label + "' not recognized (best fitness " + std::to_string(rec.fitness) + ")";
    seen.end = StageEnd::kTurnOver;
  }
  return seen;
}

CollisionWorld MapWorkspace(const TurnContext& t, const ProductSpec& spec, const Perceived& seen, TargetRecord& rec) {
  const auto t0 = WallClock::now();
  CollisionWorld collision = MappedCollisionWorld(t.w, t.robot, {AroundProduct(spec, seen.X_BO, kLeftOutPadding)},
                                                  nullptr, {seen.tray_products});
  rec.times.push_back({"map", SecondsSince(t0), 0});
  return collision;
}

Place ChoosePlace(const TurnContext& t, const ProductSpec& spec, TargetRecord& rec, TargetFacts& facts) {
  Place place;
  place.radius_m = spec.FootprintRadius() + kPlaceSideClearance;
  const auto kept = t.places.find(rec.instance);
  if (kept == t.places.end()) ThrowInvalid("task: no row place was planned for '" + rec.instance + "'");
  const Expected<Vec3>& point = kept->second;
  if (!point.ok()) {
    facts.plan_failure = TargetFacts::PlanFailure::kNoPlan;
    rec.message = point.error().message;
    place.end = StageEnd::kTurnOver;
    return place;
  }
  place.point_B = point.value();
  rec.place_point_B = place.point_B;
  return place;
}

namespace {

// Tells the faults each executed phase's planned duration, for their random times.
void TellFaultsThePhases(const TurnContext& t, const std::string& label, const Planned& planned) {
  std::vector<std::string> names;
  std::vector<double> durations;
  for (size_t p = 0; p < planned.plan.phases.size(); ++p) {
    names.push_back(planned.plan.phases[p].name);
    durations.push_back(planned.timed.phases[p].duration());
  }
  t.faults.PlanTimed(label, names, durations);
}

}  // namespace

Planned PlanTurn(const TurnContext& t, CollisionWorld& collision, const ProductSpec& spec, const Pose& X_BO,
                 const Place& place, TargetRecord& rec, TargetFacts& facts) {
  auto planner = MakeJointPlanner(t.options.planner, collision,
                                  TaskPlannerOptions(t.w.scenario().seed, t.options.planning_budget, t.options.carry_tilt_deg));
  if (!planner.ok()) throw RestockError(planner.error());
  auto joints = t.robot.ReadJointState();
  if (!joints.ok()) {
    rec.message = joints.error().message;
    rec.cause = FailureCause::kLinkLost;
    return EndedAt<Planned>(StageEnd::kRunOver);
  }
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
  const VecX q_start = Eigen::Map<const VecX>(joints.value().position_rad.data(),
                                              static_cast<Eigen::Index>(joints.value().position_rad.size()));
  const TaskRequest request = ShelfTaskRequest(t.w, collision.chain(), spec, X_BO, place.point_B, q_start);
  auto plan = PlanTask(collision, request, counted);
  Expected<TimedTaskPlan> timed = MakeError(ErrorCode::kNotFound, "no plan");
  if (plan.ok())
    timed = TimeShelfTask(collision.chain(), spec, plan.value(), request.tcp_frame, t.robot.Info().gripper_max_force_n);
  if (!plan.ok() || !timed.ok()) {
    const Error& e = plan.ok() ? timed.error() : plan.error();
    rec.message = "plan: " + e.message;
    // No grasp: the grasp planner found none that the task can use; any other failure is the plan's.
    facts.plan_failure = e.message.find("grasp planner:") != std::string::npos ? TargetFacts::PlanFailure::kNoGrasp
                                                                               : TargetFacts::PlanFailure::kNoPlan;
    return EndedAt<Planned>(StageEnd::kTurnOver);
  }
  Planned planned{StageEnd::kNext, std::move(plan).value(), std::move(timed).value()};
  rec.grasp_rule = planned.plan.grasp.rule;
  TellFaultsThePhases(t, rec.label, planned);
  return planned;
}

namespace {

// The grasp's slip and the hardest press, followed over the executed cycles.
struct GraspWatch {
  bool lifted = false, released = false;
  Pose X_TO_lift = Pose::Identity();
};

// The first product other than `held_body` standing the judge's others_moved_m or more from where
// `before` (TrueProductPoses' order: the world's products) had it, as an index into both.
std::optional<size_t> FirstOtherMoved(const World& w, int held_body, const std::vector<ProductTruth>& before) {
  const double bound_m = PlacementCriteria{}.others_moved_m;
  const auto& products = w.ids().products;
  for (size_t i = 0; i < products.size(); ++i)
    if (products[i].body != held_body &&
        (BodyPose(w, products[i].body).translation() - before[i].X_BO.translation()).norm() >= bound_m)
      return i;
  return std::nullopt;
}

// The executor's configuration: the reactive layer as asked, and the named grasp controller.
ExecutorConfig TurnExecutorConfig(const TurnContext& t, const ProductSpec& spec) {
  ExecutorConfig ec;
  ec.reactive = t.options.reactive;
  const std::string controller = t.options.grasp_control == "constant" ? "constant_max" : t.options.grasp_control;
  auto grasp = NamedGraspController(controller, spec.mass_kg, spec.friction, t.robot.Info().gripper_max_force_n);
  if (!grasp.ok()) throw RestockError(grasp.error());
  ec.grasp = grasp.value();
  return ec;
}

}  // namespace

void Execute(const TurnContext& t, const CollisionWorld& collision, const ProductSpec& spec, const Planned& planned,
             int body, const std::vector<ProductTruth>& before, TargetRecord& rec, TargetFacts& facts) {
  World& w = t.w;
  PressRules press_rules;
  press_rules.held_supports = {"tray_deck", "shelf_board_" + std::to_string(t.options.board)};
  const ExecutorConfig ec = TurnExecutorConfig(t, spec);
  const SlipCriteria slip_bound;  // the judge's, so a press after a judged slip is the slip's
  GraspWatch g;
  int phase = -1;
  double phase_t0_s = 0;
  std::map<int, std::string> last_touch;  // product body: what of the robot (or held product) last touched it
  auto cycle = [&](const ExecutionSample& s) {
    SyncJudge(t, rec);
    if (s.phase != phase) {
      phase = s.phase;
      phase_t0_s = s.t_s;
    }
    if (rec.first_other_moved.instance.empty()) {
      for (const Touch& touch : RobotTouches(w, body)) last_touch[touch.product_body] = touch.by;
      if (std::optional<size_t> i = FirstOtherMoved(w, body, before)) {
        const int moved = w.ids().products[*i].body;
        rec.first_other_moved = {before[*i].instance, planned.plan.phases[s.phase].name,
                                 last_touch.count(moved) ? last_touch[moved] : "", s.t_s - phase_t0_s, t.robot.Now()};
      }
    }
    const Pose X_TO = SitePose(w, w.ids().tcp_site).inverse() * BodyPose(w, body);
    if (!g.lifted && s.action == "move" && s.phase == 2) {
      g.lifted = true;
      g.X_TO_lift = X_TO;
    }
    if (g.lifted && !g.released) {
      if (s.action == "release") {
        g.released = true;
      } else {
        rec.slip_mm = std::max(rec.slip_mm, 1000 * (X_TO.inverse().translation() - g.X_TO_lift.inverse().translation()).norm());
        rec.slip_deg = std::max(rec.slip_deg, Eigen::AngleAxisd(X_TO.linear() * g.X_TO_lift.linear().transpose()).angle() * 180 / M_PI);
      }
    }
    // The product's own presses count while the hand holds it as it took it: once it has slipped
    // beyond the slip bounds or left the pads, what it hits is the slip's or the drop's doing (the
    // cause met first), not a collision of the arm's motion.
    const bool held = std::max(s.normal_n[0], s.normal_n[1]) > ec.contact_force_n &&
                      rec.slip_mm <= 1000 * slip_bound.slip_m && rec.slip_deg <= slip_bound.slip_deg;
    const Press p = LargestPress(w, held ? body : -1, press_rules);
    if (p.force_n > rec.peak_press.force_n) rec.peak_press = p;
    if (t.sim) t.faults.AfterCycle(*t.sim, rec.label, planned.plan.phases[s.phase].name, t.robot.Now(), body);
    if (t.watch.cycle) t.watch.cycle(w, rec, s);
  };
  const auto t0 = WallClock::now();
  const double sim0 = t.robot.Now();
  rec.execution = ExecuteTaskPlan(t.robot, collision.chain(), planned.plan, planned.timed, ec, cycle);
  rec.times.push_back({"execute", SecondsSince(t0), t.robot.Now() - sim0});
  facts.executed = true;
  facts.stop = rec.execution.stop;
  facts.timed_out = rec.execution.duration_s > t.options.turn_budget_s;
  if (rec.execution.stop != ExecutionStop::kCompleted) rec.message = rec.execution.message;
}

void Settle(const TurnContext& t, TargetRecord& rec) {
  const auto t0 = WallClock::now();
  const double sim0 = t.robot.Now();
  const bool link_ok = rec.execution.stop != ExecutionStop::kLinkLost;
  for (int k = 0; link_ok && k < static_cast<int>(t.options.settle_s / t.robot.Info().command_period_s); ++k)
    if (!t.robot.WaitForNextCycle().ok()) break;
  if (!link_ok && t.sim) t.sim->RunDisconnected(t.options.settle_s);  // the robot's controller holds the arm
  rec.times.push_back({"settle", SecondsSince(t0), t.robot.Now() - sim0});
}

namespace {

// Why a placement failed, in numbers, when no stage before the judge said why.
std::string PlacementMessage(const TargetRecord& rec) {
  std::ostringstream m;
  m << std::fixed << std::setprecision(1) << "placement fails '" << rec.verdict.failed << "': "
    << 1000 * rec.verdict.position_error_m << " mm from the target, tilted " << rec.verdict.tilt_deg << " deg, "
    << 1000 * rec.verdict.height_above_board_m << " mm above the board; moved " << rec.slip_mm << " mm / "
    << rec.slip_deg << " deg in the grasp";
  if (!rec.first_other_moved.instance.empty())
    m << "; " << rec.first_other_moved.instance << " first moved past " << 1000 * PlacementCriteria{}.others_moved_m
      << " mm " << rec.first_other_moved.into_phase_s << " s into the " << rec.first_other_moved.phase
      << (rec.first_other_moved.last_touched_by.empty() ? "" : ", last touched by " + rec.first_other_moved.last_touched_by);
  return m.str();
}

}  // namespace

void Judge(const TurnContext& t, int body, const Place& place, const std::vector<ProductTruth>& before,
           TargetRecord& rec, TargetFacts& facts) {
  SyncJudge(t, rec);
  const World& w = t.w;
  PlacementFacts pf;
  pf.X_BO = BodyPose(w, body);
  pf.target_B = place.point_B;
  pf.board_top_z = w.layout().shelf_board_z[t.options.board];
  const auto after = TrueProductPoses(w);
  for (size_t i = 0; i < after.size(); ++i)
    if (after[i].instance != rec.instance)
      pf.others.push_back({after[i].instance, (after[i].X_BO.translation() - before[i].X_BO.translation()).norm()});
  pf.peak_press_n = rec.peak_press.force_n;
  rec.verdict = JudgePlacement(pf);
  if (rec.message.empty() && !rec.verdict.success) rec.message = PlacementMessage(rec);
  facts.verdict = rec.verdict;
  facts.peak_press_n = rec.peak_press.force_n;
  facts.slip_m = rec.slip_mm / 1000;
  facts.slip_deg = rec.slip_deg;
}

}  // namespace restock
