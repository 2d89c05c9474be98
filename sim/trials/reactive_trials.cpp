#include "sim/trials/reactive_trials.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/world/chain_from_mjcf.h"
#include "sim/judge/contact_monitor.h"
#include "sim/sensors/ground_truth.h"
#include "sim/sensors/proximity_rays.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/task/planning_scene.h"

namespace restock {
namespace {

constexpr double kReactiveSettleS = 0.5;               // products at rest before anything moves (ours)
constexpr double kProductSettleS = 1.0;        // after the run, before the placement is judged (ours)
constexpr int kPlaceBoard = 1;
constexpr double kJudgeOpeningStepM = 5e-4;    // the judge's fingers re-posed when the real ones move more
constexpr uint64_t kOffsetStream = 0x7eac7eacULL;  // the trial's offsets, apart from IK and STOMP

// The scenario with the unmapped stock moved to `stock_y`.
Scenario TrialScenario(const ReactiveTrialOptions& o, double stock_y) {
  Scenario s = LoadScenario(o.scenario, DefaultWorldPaths().assets_dir);
  OverrideSeed(s, o.seed);
  auto stock = std::find_if(s.shelf.begin(), s.shelf.end(), [](const ProductPlacement& p) { return p.unmapped; });
  if (s.tray.empty() || stock == s.shelf.end())
    ThrowInvalid(o.scenario + ": a reactive trial needs a tray product and an 'unmapped: true' shelf product");
  stock->X_BO->translation().y() = stock_y;
  return s;
}

// The trial's draws: where the stock stands, the gap beside it, the side and the slant.
struct TrialDraw {
  double stock_y = 0, gap = 0, slant_deg = 0;
  int side = 1;
};
TrialDraw DrawOffsets(const ReactiveTrialOptions& o) {
  std::mt19937_64 rng(o.seed ^ kOffsetStream);
  TrialDraw d;
  d.stock_y = std::uniform_real_distribution<double>(-0.12, 0.12)(rng);
  d.gap = std::uniform_real_distribution<double>(o.gap_min_m, o.gap_max_m)(rng);
  d.slant_deg = std::uniform_real_distribution<double>(o.slant_min_deg, o.slant_max_deg)(rng);
  d.side = std::bernoulli_distribution(0.5)(rng) ? 1 : -1;
  return d;
}

std::unique_ptr<World> SettledWorld(const ReactiveTrialOptions& o, double stock_y) {
  auto w = World::Build(TrialScenario(o, stock_y), DefaultWorldPaths());
  w->Settle(kReactiveSettleS);
  return w;
}

const ProductPlacement& UnmappedPlacement(const World& w) {
  for (const auto& p : w.scenario().shelf)
    if (p.unmapped) return p;
  ThrowInvalid("reactive trial: no unmapped stock");
}

}  // namespace

Expected<ReactiveTrialPlan> PlanReactiveTrial(const ReactiveTrialOptions& options) {
  const TrialDraw draw = DrawOffsets(options);
  const std::unique_ptr<World> w = SettledWorld(options, draw.stock_y);
  const ProductPlacement& target = w->scenario().tray.front();
  const ProductSpec& spec = SpecOf(target, w->scenario().catalogs);
  const ProductPlacement& stock = UnmappedPlacement(*w);
  const ProductSpec& stock_spec = SpecOf(stock, w->scenario().catalogs);
  Pose X_BO = Pose::Identity();
  for (const ProductTruth& t : TrueProductPoses(*w))
    if (t.instance == target.instance) X_BO = t.X_BO;
  // The planner knows every product but the target and the unmapped stock (the map misses it).
  auto world = SceneCollisionWorld(*w);
  if (!world.ok()) return world.error();
  AddTrueProductBoxes(world.value(), *w, [&](const ProductTruth& t) {
    return t.instance != target.instance && t.instance != stock.instance;
  });
  ReactiveTrialPlan trial;
  trial.options = options;
  trial.stock_y_m = draw.stock_y;
  trial.gap_m = draw.gap;
  trial.slant_deg = draw.slant_deg;
  trial.side = draw.side;
  const FixtureLayout& L = w->layout();
  const double stock_half_y = stock_spec.bounds.sizes().y() / 2, product_half = spec.GraspWidth() / 2;
  trial.place_point_B = Vec3(L.shelf_front_x - options.place_depth_m,
                             draw.stock_y - draw.side * (stock_half_y + draw.gap + product_half),
                             L.shelf_board_z[kPlaceBoard]);
  const double a = draw.slant_deg * M_PI / 180;
  TaskRequest request;
  request.q_start = ArmJoints(*w);
  request.product = spec;
  request.X_BO_product = X_BO;
  request.place_point_B = trial.place_point_B;
  request.place_approach_B = Vec3(-std::cos(a), draw.side * std::sin(a), 0);  // slanting towards the stock
  request.tcp_frame = world.value().chain().FrameIndex(w->robot().tcp_site).value();
  request.ik_seed = options.seed;
  auto task = PlanTimedTask(world.value(), request, options.seed);
  if (!task.ok()) return task.error();
  trial.plan = std::move(task.value().plan);
  trial.timed = std::move(task.value().timed);
  return trial;
}

bool StockSeenBeforeTouched(const ReactiveTrialResult& r) {
  if (!r.first_contact_s) return true;
  // Both times are whole cycles: "more than one period" is two or more, half a period of rounding.
  return r.stock_seen_s && *r.first_contact_s - *r.stock_seen_s > 1.5 * r.period_s;
}

ReactiveTrialResult RunReactiveTrial(const ReactiveTrialPlan& trial, bool reactive) {
  MujocoBackend backend(SettledWorld(trial.options, trial.stock_y_m), nullptr);
  World& w = backend.mutable_world();
  const SerialChain chain = ArmChain(w).value();
  const ProductPlacement& target = w.scenario().tray.front();
  const std::string stock_instance = UnmappedPlacement(w).instance;
  int product = -1, stock = -1;
  for (const auto& p : w.ids().products) {
    if (p.instance == target.instance) product = p.body;
    if (p.instance == stock_instance) stock = p.body;
  }
  // Whether a sensor's ray meets the stock within its trigger distance now, from ground truth
  // (read with the layer off too: it tells a trial the sensors could see from one they could not).
  const ReactiveMotionConfig sensing;
  auto sees_stock = [&]() {
    for (int k = 0; k < 4; ++k) {
      int geom = -1;
      const double d = RayDistance(w.model(), w.data(), w.ids().proximity_site[k], &geom);
      if (geom >= 0 && w.model()->geom_bodyid[geom] == stock && d < sensing.triggers[k].on_m) return true;
    }
    return false;
  };
  PressRules press_rules;
  press_rules.fixture_prefixes = {"shelf"};
  press_rules.held_supports = {"shelf_board_" + std::to_string(kPlaceBoard)};
  // The judge's distance world: the robot with its fingers as they are now, the stock and the
  // shelf's walls and boards but the one the product is placed on, all at their true poses.
  auto make_judge = [&]() {
    CollisionWorld j(chain, ArmGeometry(w, chain).value());
    for (const CollisionShape& f : StaticFixtures(w).value())
      if (f.name.rfind("shelf", 0) == 0 && f.name != "shelf_board_" + std::to_string(kPlaceBoard)) j.AddFixture(f);
    AddTrueProductBoxes(j, w, [](const ProductTruth& t) { return t.role == "shelf"; });
    return j;
  };
  CollisionWorld judge = make_judge();
  const int tcp_frame = chain.FrameIndex(w.robot().tcp_site).value();

  ReactiveTrialResult r;
  r.period_s = backend.Info().command_period_s;
  int judged_phase = -1;
  double judged_opening = 0;
  auto hook = [&](const ExecutionSample& s) {
    // Contacts of the robot, or of the held product, with the stock or the shelf above the
    // threshold; the product may rest on the board it is placed on.
    const Press press = LargestPress(w, product, press_rules);
    r.peak_contact_n = std::max(r.peak_contact_n, press.force_n);
    if (press.force_n > kReactiveContactThresholdN && !r.collided) {
      r.collided = true;
      r.first_contact = press.pair;
      r.first_contact_s = s.t_s;
    }
    if (!r.stock_seen_s && sees_stock()) r.stock_seen_s = s.t_s;
    // The true distance in the shelf: the release carrying the product as it sits in the hand now.
    if (s.phase < 3) return;
    // The judge's fingers follow the real ones (closed on the product through the place, opened
    // before the retreat); the product rides in the hand as it sits now while it is carried.
    if (s.phase != judged_phase || std::fabs(s.opening_m - judged_opening) > kJudgeOpeningStepM) {
      judge = make_judge();
      judged_phase = s.phase;
      judged_opening = s.opening_m;
      if (s.phase == 3) {
        const ProductSpec& spec = SpecOf(target, w.scenario().catalogs);
        CollisionShape held;
        held.type = CollisionShape::Type::kBox;
        held.size = spec.bounds.sizes();
        held.X_FS = SitePose(w, w.ids().tcp_site).inverse() * BodyPose(w, product) *
                    Eigen::Translation3d(spec.bounds.center());
        held.name = "held product";
        judge.Attach(held, tcp_frame);
      }
    }
    const double dist = judge.Clearance(s.q_measured).clearance_m;
    r.min_distance_m = std::min(r.min_distance_m.value_or(dist), dist);
    r.t_s.push_back(s.t_s);
    r.distance_m.push_back(dist);
  };
  ExecutorConfig ec;
  ec.reactive = reactive;
  ec.grasp.pad.mu = SpecOf(target, w.scenario().catalogs).friction;
  r.execution = ExecuteTaskPlan(backend, chain, trial.plan, trial.timed, ec, hook);
  // Let the product come to rest, then judge where it stands.
  for (int k = 0; k < static_cast<int>(kProductSettleS / backend.Info().command_period_s); ++k)
    if (!backend.WaitForNextCycle().ok()) break;
  const Vec3 base_B = BodyPose(w, product).translation();
  r.placement_error_m = (base_B - trial.place_point_B).head<2>().norm();
  return r;
}

}  // namespace restock
