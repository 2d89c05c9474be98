#include "sim/trials/grasp_trials.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/sensors/ground_truth.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/judge/placement_judge.h"
#include "sim/task/planning_scene.h"
#include "sim/task/scene_draw.h"
#include "sim/world/soft_pads.h"

namespace restock {
namespace {

constexpr double kTrialSettleS = 0.5;     // products come to rest before anything moves (ours)
constexpr double kPulseLeadS = 0.4;       // hold before the first pulse (ours)
constexpr double kPulseSpacingS = 0.9;    // one pulse every 0.9 s (ours)
constexpr double kHoldTailS = 0.6;        // hold after the last pulse (ours)
constexpr uint64_t kPulseStream = 0x5eed5eedULL;  // the pulses' random stream, apart from the plan's

// The trial's scenario: the file, the seed, and the product in the first tray slot.
Scenario TrialScenario(const GraspTrialOptions& o) {
  Scenario s = LoadScenario(o.scenario, DefaultWorldPaths().assets_dir);
  OverrideSeed(s, o.seed);
  if (s.tray.empty()) ThrowInvalid(o.scenario + ": a grasp trial needs a tray product to replace");
  if (!s.catalogs.front().Find(o.product))
    ThrowInvalid("grasp trial: product '" + o.product + "' is not in object set " +
                 std::to_string(s.catalogs.front().set_id));
  s.tray.front().label = o.product;
  s.tray.front().instance = o.product;
  return s;
}

// The trial's world at the tray draw `layout_draw` (the plan's, resolved against the arm's reach).
std::unique_ptr<World> SettledWorld(const GraspTrialOptions& o, int layout_draw) {
  Scenario s = TrialScenario(o);
  s.layout_draw = layout_draw;
  auto w = World::Build(std::move(s), DefaultWorldPaths());
  w->Settle(kTrialSettleS);
  return w;
}

std::vector<DisturbancePulse> DrawPulses(const GraspTrialOptions& o, double weight_n) {
  std::mt19937_64 rng(o.seed ^ kPulseStream);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> share(0.5, 1.0), length(0.2, 0.4);
  auto direction = [&] {
    Vec3 v(gauss(rng), gauss(rng), gauss(rng));
    return Vec3(v.normalized());
  };
  std::vector<DisturbancePulse> pulses;
  for (int k = 0; k < o.pulses; ++k) {
    DisturbancePulse p;
    p.start_s = kPulseLeadS + k * kPulseSpacingS;
    p.duration_s = length(rng);
    p.force_W = direction() * share(rng) * o.pulse_force_weights * weight_n;
    p.torque_W = direction() * share(rng) * weight_n * o.pulse_torque_lever_m;
    pulses.push_back(p);
  }
  return pulses;
}

// The plan up to the end of the carry, then a hold at its last configuration.
void TruncateToHold(TaskPlan& plan, TimedTaskPlan& timed, double hold_s) {
  constexpr int kCarryPhases = 3;  // pre-grasp, grasp, manipulation
  plan.phases.resize(kCarryPhases);
  timed.phases.resize(kCarryPhases);
  SampledTrajectory& s = timed.samples;
  size_t n = 0;
  while (n < s.q.size() && timed.phase_of_sample[n] < kCarryPhases) ++n;
  s.q.resize(n);
  s.qd.resize(n);
  s.qdd.resize(n);
  timed.phase_of_sample.resize(n);
  const VecX q = s.q.back(), zero = VecX::Zero(q.size());
  TaskPhase hold;
  hold.name = "hold";
  hold.carrying = true;
  hold.waypoints = {q};
  plan.phases.push_back(hold);
  QuinticTrajectory still;
  still.knot_times = {0, hold_s};
  still.waypoints = {q, q};
  still.velocities = {zero, zero};
  still.accelerations = {zero, zero};
  timed.phases.push_back(still);
  for (int k = 0; k < static_cast<int>(std::ceil(hold_s / s.period_s)); ++k) {
    s.q.push_back(q);
    s.qd.push_back(zero);
    s.qdd.push_back(zero);
    timed.phase_of_sample.push_back(kCarryPhases);
  }
}

// The judge's least holding force for the product at rest in the grasp now: per pad, half the
// weight's component in the pad plane and half the gravity moment about the grasp axis.
double StaticMinimum(const World& w, int body, double mass, double mu) {
  const mjData* d = w.data();
  const Vec3 pl(d->site_xpos + 3 * w.ids().pad_site[0]), pr(d->site_xpos + 3 * w.ids().pad_site[1]);
  const Vec3 axis = (pr - pl).normalized(), mid = 0.5 * (pl + pr);
  const Vec3 weight(0, 0, -mass * kGravity), com(d->xipos + 3 * body);
  const double moment = std::fabs((com - mid).cross(weight).dot(axis));
  const double in_plane = (weight - weight.dot(axis) * axis).norm();
  return PadHoldingForce(PadContactLaw{}, mu, in_plane / 2, moment / 2);
}

double HalfSine(double t, double duration) { return t >= 0 && t <= duration ? std::sin(M_PI * t / duration) : 0; }

}  // namespace

Expected<GraspTrialPlan> PlanGraspTrial(const GraspTrialOptions& options) {
  GraspTrialPlan trial;
  trial.options = options;
  // A draw the arm cannot take the product from is drawn again, as for every task scene.
  const Scenario drawn = ResolveReachableDraw(TrialScenario(options), DefaultWorldPaths());
  trial.layout_draw = drawn.layout_draw;
  trial.rejected_draws = static_cast<int>(drawn.rejected_draws.size());
  const std::unique_ptr<World> w = SettledWorld(options, trial.layout_draw);
  const ProductSpec& spec = *w->scenario().catalogs.front().Find(options.product);
  trial.product_mass_kg = spec.mass_kg;
  trial.product_mu = spec.friction;
  Pose X_BO = Pose::Identity();
  for (const ProductTruth& t : TrueProductPoses(*w))
    if (t.instance == options.product) X_BO = t.X_BO;
  auto world = SceneCollisionWorld(*w);
  if (!world.ok()) return world.error();
  // Every product but the target, at its true pose: this benchmark measures the grasp controller.
  AddTrueProductBoxes(world.value(), *w, [&](const ProductTruth& t) { return t.instance != options.product; });
  const SerialChain& chain = world.value().chain();
  auto place = ShelfPlacePoint(*w, 1, spec.FootprintRadius() + kPlaceSideClearance, std::nullopt, kPlaceDepth);
  if (!place.ok()) return place.error();
  TaskRequest request;
  request.q_start = ArmJoints(*w);
  request.product = spec;
  request.X_BO_product = X_BO;
  request.place_point_B = place.value();
  request.tcp_frame = chain.FrameIndex(w->robot().tcp_site).value();
  request.ik_seed = options.seed;
  auto task = PlanTimedTask(world.value(), request, options.seed);
  if (!task.ok()) return task.error();
  trial.plan = std::move(task.value().plan);
  trial.timed = std::move(task.value().timed);
  trial.pulses = DrawPulses(options, spec.mass_kg * kGravity);
  const double hold_s = kPulseLeadS + options.pulses * kPulseSpacingS + kHoldTailS;
  TruncateToHold(trial.plan, trial.timed, hold_s);
  return trial;
}

GraspTrialResult RunGraspTrial(const GraspTrialPlan& trial, const GraspForceConfig& config) {
  MujocoBackend backend(SettledWorld(trial.options, trial.layout_draw), nullptr);
  World& w = backend.mutable_world();
  const SerialChain chain = ArmChain(w).value();
  int body = -1;
  for (const auto& p : w.ids().products)
    if (p.instance == trial.options.product) body = p.body;
  const double mass = trial.product_mass_kg;
  GraspTrialResult r;
  r.weight_n = mass * kGravity;

  ExecutorConfig ec;
  ec.reactive = false;  // the grasp controller alone is under test
  ec.grasp = config;
  bool lifted = false;
  Pose X_TO_0 = Pose::Identity();
  double hold_start = -1, grip_sum = 0, need_sum = 0;
  int grip_n = 0;
  const double period = backend.Info().command_period_s;
  auto hook = [&](const ExecutionSample& s) {
    mjData* d = w.data();
    const Pose X_TO = SitePose(w, w.ids().tcp_site).inverse() * BodyPose(w, body);
    if (!lifted && s.action == "move" && s.phase == 2) {
      lifted = true;
      X_TO_0 = X_TO;
    }
    double slip_m = 0, slip_deg = 0;
    if (lifted) {
      // Slip at the contact: where the TCP (between the pads) sits on the product, then the turn.
      slip_m = (X_TO.inverse().translation() - X_TO_0.inverse().translation()).norm();
      slip_deg = Eigen::AngleAxisd(X_TO.linear() * X_TO_0.linear().transpose()).angle() * 180 / M_PI;
      r.slip_mm = std::max(r.slip_mm, slip_m * 1000);
      r.slip_deg = std::max(r.slip_deg, slip_deg);
      if (s.phase == 2) {
        r.carry_slip_mm = r.slip_mm;
        r.carry_slip_deg = r.slip_deg;
      }
      const double grip = 0.5 * (s.normal_n[0] + s.normal_n[1]);
      grip_sum += grip;
      need_sum += StaticMinimum(w, body, mass, trial.product_mu);  // the weight's need in this pose
      ++grip_n;
      r.grip_peak_n = std::max(r.grip_peak_n, grip);
    }
    r.slip_trace_mm.push_back(slip_m * 1000);
    r.slip_trace_deg.push_back(slip_deg);
    // The hold: the static minimum at its start, then the pulses for the next cycle.
    if (s.phase == 3 && hold_start < 0) {
      hold_start = s.t_s;
      r.static_min_n = StaticMinimum(w, body, mass, trial.product_mu);
    }
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    if (hold_start >= 0) {
      const double t = s.t_s - hold_start + 0.5 * period;
      for (const DisturbancePulse& p : trial.pulses) {
        const double a = HalfSine(t - p.start_s, p.duration_s);
        force += a * p.force_W;
        torque += a * p.torque_W;
      }
    }
    for (int k = 0; k < 3; ++k) {
      d->xfrc_applied[6 * body + k] = force[k];
      d->xfrc_applied[6 * body + 3 + k] = torque[k];
    }
  };
  r.execution = ExecuteTaskPlan(backend, chain, trial.plan, trial.timed, ec, hook);
  r.grip_mean_n = grip_n ? grip_sum / grip_n : 0;
  r.static_need_mean_n = grip_n ? need_sum / grip_n : 0;
  r.dropped = IsDrop(r.execution.stop);  // the task judge's definition
  return r;
}

}  // namespace restock
