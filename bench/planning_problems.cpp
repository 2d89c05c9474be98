#include "bench/planning_problems.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/joint_path.h"
#include "core/planning/path_validity.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/planning_scene.h"
#include "sim/task/planning_setup.h"

namespace restock {
namespace {

constexpr double kLiftHeight = 0.20;  // ours: "lifting" raises the product 20 cm off the tray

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

// The lift's goal: the grasp pose 20 cm higher, product held; nothing when that is out of reach
// or collides.
std::optional<VecX> LiftedPose(CollisionWorld& world, const TaskKeyframes& t) {
  const VecX q_grasp = t.approach.back();
  world.Attach(t.carried, t.carried_frame);
  Pose X_up = ForwardKinematics(world.chain(), q_grasp, t.carried_frame);
  X_up.translation().z() += kLiftHeight;
  IkOptions o;
  o.type = IkSolveType::kDistance;
  auto up = SolveIk(world.chain(), t.carried_frame, X_up, q_grasp, o);
  const bool up_ok = up.ok() && !world.Check(up.value().q).colliding;
  world.Detach();
  if (!up_ok) return std::nullopt;
  return up.value().q;
}

}  // namespace

std::optional<PlanningTrialSetup> DrawPlanningProblems(MujocoBackend& backend, uint64_t seed, std::string* why) {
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
    const std::optional<VecX> q_up = LiftedPose(world, t);
    if (!q_up) {
      *why += p.label + ": the lifted pose is out of reach or collides\n";
      continue;
    }
    PlanningTrialSetup s;
    s.target = p.label;
    s.task = t;
    s.target_box = TargetObstacle(req);
    s.world.emplace(std::move(world));
    // Pre-grasp, grasp, pre-place, place next to the stock, and backed out of the shelf, gripper open.
    s.problems = {{0, req.q_start, t.approach.front(), false},
                  {1, t.approach.back(), *q_up, true},
                  {2, *q_up, t.release.front(), true},
                  {3, t.release.front(), t.release.back(), true},
                  {4, t.retreat.back(), req.q_start, false}};
    return s;
  }
  return std::nullopt;
}

PlanningRun SolveAndJudge(const std::string& name, const PlanningProblem& problem, CollisionWorld& world,
                          const TaskKeyframes& task, const JointPlannerOptions& options, const MotionLimits& limits) {
  PlanningRun run;
  run.planner = name;
  run.scenario = problem.scenario;
  if (problem.carrying) world.Attach(task.carried, task.carried_frame);
  auto planner = MakeJointPlanner(name, world, options);
  if (!planner.ok()) throw RestockError(planner.error());
  const auto t0 = std::chrono::steady_clock::now();
  auto plan = planner.value()(problem.start, problem.goal);
  run.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!plan.ok()) {
    run.error = plan.error().message;
    world.Detach();
    return run;
  }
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
  if (auto fit = FitQuintic(q, limits); fit.ok()) {
    const JerkStats j = MeasureJerk(fit.value());
    run.jerk_mean = j.mean;
    run.jerk_max = j.max;
  }
  world.Detach();
  return run;
}

}  // namespace restock
