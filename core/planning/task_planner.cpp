#include "core/planning/task_planner.h"

#include "core/catalog/product_symmetry.h"
#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/carry_timing.h"
#include "core/planning/path_parameterization.h"
#include "core/planning/stomp.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

namespace restock {
namespace {

Pose Shifted(const Pose& X, const Vec3& d_B) {
  Pose out = X;
  out.translation() += d_B;
  return out;
}

// "part with other at x, y, z m", for error messages.
std::string Describe(const CollisionReport& c) {
  char at[64];
  std::snprintf(at, sizeof(at), " at %.3f, %.3f, %.3f m", c.where_B.x(), c.where_B.y(), c.where_B.z());
  return c.robot_part + " with " + c.other + at;
}

// The first collision along a path checked every `step_rad` per joint (none: not colliding).
CollisionReport FirstCollision(const CollisionWorld& world, const std::vector<VecX>& path, double step_rad) {
  CollisionReport hit;
  VisitAlong(path, step_rad, [&](const VecX& q) {
    hit = world.Check(q);
    return !hit.colliding;
  });
  return hit;
}

Error PhaseError(const std::string& phase, const Error& e) { return MakeError(e.code, phase + ": " + e.message); }

// The clearance between the fixtures and the arm short of its hand (the joints before the last) at q.
CollisionReport LinkFixtureClearance(const CollisionWorld& world, const VecX& q, const TaskRequest& r) {
  return world.FixtureClearance(q, world.chain().dof() - 1, 2 * r.link_fixture_margin_m);
}

// Whether the arm short of its hand stays `floor_m` from every fixture from a to b, checked every
// check_step_rad; the error names the link, the fixture and the distance.
Status LinksClearOfFixtures(const CollisionWorld& world, const VecX& a, const VecX& b, const TaskRequest& r,
                            double floor_m) {
  CollisionReport nearest;
  nearest.clearance_m = INFINITY;
  VisitAlong({a, b}, r.check_step_rad, [&](const VecX& q) {
    const CollisionReport c = LinkFixtureClearance(world, q, r);
    if (c.clearance_m < nearest.clearance_m) nearest = c;
    return c.clearance_m >= floor_m;
  });
  if (nearest.clearance_m >= floor_m) return Status::Ok();
  char mm[32];
  std::snprintf(mm, sizeof(mm), "%.1f mm", 1000 * nearest.clearance_m);
  return MakeError(ErrorCode::kNotFound, "brings " + nearest.robot_part + " within " + mm + " of " + nearest.other +
                                             " (the arm keeps " + std::to_string(static_cast<int>(std::lround(1000 * floor_m))) +
                                             " mm from fixtures)");
}

}  // namespace

CollisionShape TargetObstacle(const TaskRequest& r) {
  CollisionShape box;
  box.type = CollisionShape::Type::kBox;
  box.size = r.product.bounds.sizes();
  box.X_FS = r.X_BO_product * Eigen::Translation3d(r.product.bounds.center());
  box.name = "target " + r.product.label;
  return box;
}

double PreplaceStandoff(const TaskRequest& r, const Pose& X_BO_place) {
  Vec3 approach_B = r.place_approach_B;
  approach_B.z() = 0;
  if (r.place_behind_front_m <= 0 || approach_B.norm() < 1e-9) return r.place_approach_m;
  approach_B.normalize();
  double leading = 0;  // how far the product reaches ahead of the place point along the approach
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner = X_BO_place * r.product.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    leading = std::max(leading, (corner - r.place_point_B).dot(approach_B));
  }
  return std::max(r.place_approach_m, r.place_behind_front_m + leading + r.row_front_clearance_m);
}

namespace {

// The product's own shape where perception put it, `inset_m` inside its surface: what the open
// hand must not enter on its way in (a box, or a cylinder for an axisymmetric product; none for a
// product without symmetry, whose bounding box is no hull).
std::optional<CollisionShape> TargetHull(const TaskRequest& r, double inset_m) {
  if (r.product.symmetry == Symmetry::kNone) return std::nullopt;
  CollisionShape hull = TargetObstacle(r);
  const Vec3 size = (r.product.bounds.sizes() - Vec3::Constant(2 * inset_m)).cwiseMax(0.001);
  hull.name = "grasped " + r.product.label;
  if (r.product.symmetry == Symmetry::kAxisymmetric) {
    hull.type = CollisionShape::Type::kCylinder;
    hull.size = Vec3(0.5 * size.x(), size.z(), 0);
  } else {
    hull.size = size;
  }
  return hull;
}

}  // namespace

Expected<TaskKeyframes> PlanTaskKeyframes(CollisionWorld& world, const TaskRequest& request,
                                          const GraspPlannerConfig& grasp_config, int first_candidate) {
  const SerialChain& chain = world.chain();
  // Perception may return any pose equivalent under the product's symmetry: plan with the
  // upright one, so the grasp is taken from the side and the product lands standing.
  TaskRequest r = request;
  r.X_BO_product = UprightEquivalent(r.product, request.X_BO_product);
  if (r.q_start.size() != chain.dof() || !r.q_start.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "task: the start has " + std::to_string(r.q_start.size()) +
                                                      " joint values for " + std::to_string(chain.dof()));
  IkOptions ik;
  ik.type = IkSolveType::kDistance;
  // IK near a seed, collision-free: the seed as given, then turned so the first joint faces the
  // target (reaching behind the robot from a pose facing the tray folds the arm onto itself
  // otherwise), each with a few IK streams; when those solutions all collide (an obstacle where
  // the nearest arm posture puts the forearm), seeds scattered ever wider around both, so the
  // IK lands elsewhere on the arm's self-motion (ours: 4 streams, 12 scattered seeds, 0.2-1.2 rad).
  auto solve = [&](const Pose& X, const VecX& seed) -> Expected<VecX> {
    VecX facing = seed;
    facing[0] = std::atan2(X.translation().y(), X.translation().x());
    facing = chain.Clamp(facing);
    std::vector<std::pair<VecX, int>> seeds = {{seed, 4}, {facing, 4}};  // (seed, IK streams)
    std::mt19937_64 rng(r.ik_seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 12; ++k) {
      const double spread = 0.2 + 0.1 * k;
      VecX q = (k % 2 ? facing : seed);
      for (int j = 0; j < q.size(); ++j) q[j] += spread * unit(rng);
      seeds.push_back({chain.Clamp(q), 1});
    }
    std::string why = "no IK solution";
    for (const auto& [s0, streams] : seeds)
      for (int stream = 1; stream <= streams; ++stream) {
        IkOptions o = ik;
        o.seed = static_cast<uint64_t>(stream);
        auto s = SolveIk(chain, r.tcp_frame, X, s0, o);
        if (!s.ok()) {
          if (why == "no IK solution") why = s.error().message;
          continue;
        }
        const CollisionReport c = world.Check(s.value().q);
        if (!c.colliding) return s.value().q;
        why = "the IK solutions collide (" + Describe(c) + ")";
      }
    return MakeError(ErrorCode::kNotFound, why);
  };
  // A straight line of the TCP to X_to: poses every `cartesian_step_m` (rotation by slerp),
  // each solved by the IK from the last solution, every joint segment checked densely (ours:
  // what MoveIt's Cartesian paths do for approach and retreat).
  auto cartesian = [&](const std::string& phase, const VecX& q_from, const Pose& X_to) -> Expected<std::vector<VecX>> {
    const Pose X_from = ForwardKinematics(chain, q_from, r.tcp_frame);
    const Eigen::Quaterniond q0(X_from.linear()), q1(X_to.linear());
    const double length = (X_to.translation() - X_from.translation()).norm() + 0.1 * q0.angularDistance(q1);
    const int steps = std::max(1, static_cast<int>(std::ceil(length / r.cartesian_step_m)));
    std::vector<VecX> path = {q_from};
    // The arm short of its hand keeps its margin from the fixtures, or, where the move begins
    // nearer (a grasp low on the tray), comes no nearer than it began.
    const double link_floor_m = std::min(r.link_fixture_margin_m, LinkFixtureClearance(world, q_from, r).clearance_m);
    for (int k = 1; k <= steps; ++k) {
      const double t = double(k) / steps;
      Pose X = Pose::Identity();
      X.linear() = q0.slerp(t, q1).toRotationMatrix();
      X.translation() = X_from.translation() + t * (X_to.translation() - X_from.translation());
      IkOptions o;
      auto s = SolveIk(chain, r.tcp_frame, X, path.back(), o);
      if (!s.ok()) return MakeError(ErrorCode::kNotFound, phase + ": the straight move leaves the arm's reach at step " +
                                                              std::to_string(k) + "/" + std::to_string(steps));
      if ((s.value().q - path.back()).cwiseAbs().maxCoeff() > r.max_joint_step_rad)
        return MakeError(ErrorCode::kNotFound, phase + ": the straight move needs a joint jump at step " +
                                                   std::to_string(k) + "/" + std::to_string(steps) + " (a singularity)");
      const CollisionReport hit = FirstCollision(world, {path.back(), s.value().q}, r.check_step_rad);
      if (hit.colliding)
        return MakeError(ErrorCode::kNotFound, phase + ": the straight move collides at step " + std::to_string(k) + "/" +
                                                   std::to_string(steps) + " (" + Describe(hit) + ")");
      if (Status clear = LinksClearOfFixtures(world, path.back(), s.value().q, r, link_floor_m); !clear.ok())
        return MakeError(ErrorCode::kNotFound, phase + ": the straight move at step " + std::to_string(k) + "/" +
                                                   std::to_string(steps) + " " + clear.error().message);
      path.push_back(s.value().q);
    }
    return path;
  };

  // The approach place direction, horizontal.
  Vec3 approach_place = r.place_approach_B;
  approach_place.z() = 0;
  if (approach_place.norm() < 1e-9)
    return MakeError(ErrorCode::kInvalidArgument, "release: the place approach direction is not horizontal");
  approach_place.normalize();
  // Everything after the approach, for the grasp that ends at q_grasp: attach, lift, carry to the
  // pre-place pose, release, retreat.
  auto after_grasp = [&](TaskKeyframes& keys) -> Status {
    const VecX q_grasp = keys.approach.back();
    // The product as held: its bounding box less a small margin, so resting on its support at the
    // lift is no collision.
    const Pose X_BT_grasp = ForwardKinematics(chain, q_grasp, r.tcp_frame);
    const Pose X_TO = X_BT_grasp.inverse() * r.X_BO_product;  // product in the TCP frame, as held
    CollisionShape held;
    held.type = CollisionShape::Type::kBox;
    held.size = (r.product.bounds.sizes() - Vec3::Constant(2 * r.held_margin_m)).cwiseMax(0.001);
    held.X_FS = X_TO;
    held.X_FS.translation() += X_TO.linear() * r.product.bounds.center();
    held.name = "carried " + r.product.label;
    keys.carried = held;
    keys.carried_frame = r.tcp_frame;
    // The TCP at the place keeps the grasp's pitch, turned about the vertical so that its approach
    // points along the place approach: the product, upright on the tray, stands upright on the
    // shelf with its base centre over the place point.
    Vec3 approach_grasp = X_BT_grasp.linear().col(0);
    approach_grasp.z() = 0;
    Pose X_BT_place = Pose::Identity();
    X_BT_place.linear() = ApproachFrame(Vec3::Zero(), approach_place).linear() *
                          ApproachFrame(Vec3::Zero(), approach_grasp).linear().transpose() * X_BT_grasp.linear();
    X_BT_place.translation() = r.place_point_B + Vec3(0, 0, r.place_height_m) - X_BT_place.linear() * X_TO.translation();
    // Pre-place: back along the approach and a little higher, so the carry ends clear of the board,
    // and out of the row when its front is known (the straight move goes in between the
    // neighbours); where the arm cannot reach that far back, the plain stand-off.
    std::vector<double> standoffs = {PreplaceStandoff(r, X_BT_place * X_TO)};
    if (standoffs.front() > r.place_approach_m) standoffs.push_back(r.place_approach_m);
    // The carried moves for one stand-off, checked with the product attached.
    auto carried = [&](double standoff, const std::vector<VecX>& lift) -> Status {
      const Pose X_BT_preplace = Shifted(X_BT_place, -standoff * approach_place + Vec3(0, 0, r.preplace_rise_m));
      auto q_preplace = solve(X_BT_preplace, lift.back());
      if (!q_preplace.ok()) return PhaseError("release (pre-place pose)", q_preplace.error());
      // In level at the pre-place height, then straight down: a product hanging lower in the hand
      // than planned touches the board on the way down (where the executor opens), not while it
      // is still moving in along the board. Where the board above leaves the wrist no room for
      // that, one straight line down to the place.
      auto in = cartesian("release (in)", q_preplace.value(), Shifted(X_BT_place, Vec3(0, 0, r.preplace_rise_m)));
      auto down = in.ok() ? cartesian("release", in.value().back(), X_BT_place) : in;
      if (down.ok()) {
        keys.release = in.value();
        keys.release.insert(keys.release.end(), down.value().begin() + 1, down.value().end());
      } else {
        auto diagonal = cartesian("release", q_preplace.value(), X_BT_place);
        if (!diagonal.ok()) return diagonal.error();
        keys.release = diagonal.value();
      }
      keys.lift = lift;
      return Status::Ok();
    };
    // The lift, straight up: the product's lower part only passes where the product itself stood,
    // so it is checked without it (a product perceived a few mm low would otherwise sink its box
    // into the deck it stands on).
    CollisionShape lifted = held;
    lifted.size.z() = std::max(0.001, held.size.z() - r.lift_m);
    lifted.X_FS.translation() += X_TO.linear() * Vec3(0, 0, 0.5 * (held.size.z() - lifted.size.z()));
    world.Attach(lifted, r.tcp_frame);
    auto lift = cartesian("manipulation (lift)", q_grasp, Shifted(X_BT_grasp, Vec3(0, 0, r.lift_m)));
    world.Detach();
    if (!lift.ok()) return lift.error();
    world.Attach(held, r.tcp_frame);  // detached on every way out
    double standoff = 0;
    Status placed = Status::Ok();
    for (double s : standoffs) {
      standoff = s;
      if ((placed = carried(s, lift.value())).ok()) break;
    }
    world.Detach();
    if (!placed.ok()) return placed;
    // Retreat: back out along the approach, the product left on the shelf.
    auto out = cartesian("retreat", keys.release.back(),
                         Shifted(X_BT_place, -std::max(r.approach_m, standoff) * approach_place));
    if (!out.ok()) return out.error();
    keys.retreat = out.value();
    return Status::Ok();
  };

  // Grasp: the first grasp frame (from `first_candidate` on) whose pre-grasp the IK reaches
  // without collision, from which a straight approach reaches the grasp, and after which every
  // later keyframe plans: a grasp that cannot be lifted or placed is no grasp for this task.
  TaskKeyframes keys;
  std::string why_not;  // each candidate's failure, for the error
  int candidate = 0;
  const CollisionShape target = TargetObstacle(r);
  auto grasp = PlanGrasp(r.product, r.X_BO_product, [&](const Pose& X_BG) {
    ++candidate;
    auto fail = [&](const std::string& why) {
      why_not += (why_not.empty() ? "" : "; ") + std::string("candidate ") + std::to_string(candidate) + ": " + why;
      return false;
    };
    if (candidate <= first_candidate) return false;
    if (r.avoid_target) world.AddFixture(target);
    auto pre = solve(Shifted(X_BG, -r.approach_m * X_BG.linear().col(0)), r.q_start);
    if (r.avoid_target) world.RemoveFixture(target.name);  // the approach goes in around it
    if (!pre.ok()) return fail("pre-grasp pose: " + pre.error().message);
    // The approach with the product itself in place: the open hand straddles it, palm clear.
    const std::optional<CollisionShape> hull = TargetHull(r, r.grasp_inset_m);
    if (hull) world.AddFixture(*hull);
    auto in = cartesian("grasp", pre.value(), X_BG);
    if (hull) world.RemoveFixture(hull->name);
    if (!in.ok()) return fail(in.error().message);
    keys.approach = in.value();
    if (Status rest = after_grasp(keys); !rest.ok()) return fail(rest.error().message);
    return true;
  }, grasp_config);
  if (!grasp.ok())
    return PhaseError("pre-grasp", why_not.empty() ? grasp.error()
                                                   : MakeError(grasp.error().code, grasp.error().message + " (" + why_not + ")"));
  keys.grasp = grasp.value();
  keys.candidate = candidate;
  return keys;
}

namespace {

// The carried box grown by `clearance_m` on every side, so the free carry keeps that far from the
// shelf and the tray: a product hangs a few mm off its planned place in the hand, and a carry
// planned to graze the target board turned E 11 deg in the grasp (bench task seed 106). Where the
// grown box would collide at either end of the carry (a lift between tall neighbours), the
// keyframes' own box.
CollisionShape CarriedWithClearance(CollisionWorld& world, const TaskKeyframes& k, double clearance_m) {
  CollisionShape grown = k.carried;
  grown.size += Vec3::Constant(2 * clearance_m);
  world.Attach(grown, k.carried_frame);
  const bool ends_free = !world.Check(k.lift.back()).colliding && !world.Check(k.release.front()).colliding;
  world.Detach();
  return ends_free ? grown : k.carried;
}

}  // namespace

Expected<TaskPlan> PlanTask(CollisionWorld& world, const TaskRequest& r, const JointPlanner& planner,
                            const GraspPlannerConfig& grasp_config) {
  // The planner's answer, re-checked for collisions at the task's own step (a planner given a
  // coarser validity step than the task's could miss a graze).
  auto plan_free = [&](const std::string& phase, const VecX& a, const VecX& b) -> Expected<std::vector<VecX>> {
    auto plan = planner(a, b);
    if (!plan.ok()) return PhaseError(phase, plan.error());
    const CollisionReport hit = FirstCollision(world, plan.value().waypoints, r.check_step_rad);
    if (hit.colliding)
      return MakeError(ErrorCode::kNotFound, phase + ": the planned path collides on the dense re-check (" +
                                                 Describe(hit) + ")");
    return std::move(plan).value().waypoints;
  };
  // The two free motions for one set of keyframes.
  auto free_motions = [&](const TaskKeyframes& k) -> Expected<TaskPlan> {
    const CollisionShape target = TargetObstacle(r);
    if (r.avoid_target) world.AddFixture(target);
    auto to_pre = plan_free("pre-grasp", r.q_start, k.approach.front());
    if (r.avoid_target) world.RemoveFixture(target.name);
    if (!to_pre.ok()) return to_pre.error();
    // Its load too, so that the planners' hold bound keeps its weight where the pads hold it. A
    // product without a mass carries none here; timing the plan (HeldLoadOf there) names it.
    auto load = HeldLoadOf(r.product, k.carried, k.grasp.across_m);
    world.Attach(CarriedWithClearance(world, k, r.carry_clearance_m), k.carried_frame,
                 load.ok() ? std::optional<HeldLoad>(load.value()) : std::nullopt);
    auto carry = plan_free("manipulation", k.lift.back(), k.release.front());
    world.Detach();
    if (!carry.ok()) return carry.error();
    TaskPlan plan;
    plan.grasp = k.grasp;
    plan.carried = k.carried;
    plan.carried_frame = k.carried_frame;
    std::vector<VecX> manipulation = k.lift;
    manipulation.insert(manipulation.end(), carry.value().begin() + 1, carry.value().end());
    plan.phases = {{"pre-grasp", to_pre.value(), false},
                   {"grasp", k.approach, false, true},
                   {"manipulation", manipulation, true},
                   {"release", k.release, true, false, true},
                   {"retreat", k.retreat, false}};
    return plan;
  };
  // When the free motions fail for one grasp, the next feasible grasp may give the planner an
  // easier problem (another pitch or face): a few are tried before giving up.
  auto keys = PlanTaskKeyframes(world, r, grasp_config);
  if (!keys.ok()) return keys.error();
  Expected<TaskPlan> plan = free_motions(keys.value());
  for (int retry = 0; retry < r.free_motion_grasp_retries && !plan.ok(); ++retry) {
    auto next = PlanTaskKeyframes(world, r, grasp_config, keys.value().candidate);
    if (!next.ok()) break;  // no further grasp: the first failure is the one to report
    keys = std::move(next);
    auto again = free_motions(keys.value());
    if (again.ok()) plan = std::move(again);
  }
  return plan;
}

std::vector<double> PhaseClearances(CollisionWorld& world, const TaskPlan& plan, double step_rad) {
  std::vector<double> out;
  for (const auto& phase : plan.phases) {
    if (phase.carrying) world.Attach(plan.carried, plan.carried_frame);
    out.push_back(MinClearanceAlong(phase.waypoints, [&](const VecX& q) { return world.Clearance(q).clearance_m; },
                                    step_rad));
    world.Detach();
  }
  return out;
}

Expected<TimedTaskPlan> TimeTaskPlan(const TaskPlan& plan, const MotionLimits& limits, double period_s,
                                     const CarryTimingFn& carry_timing, PathTiming timing) {
  TimedTaskPlan out;
  out.samples.period_s = period_s;
  for (size_t k = 0; k < plan.phases.size(); ++k) {
    // kTimeOptimal's path is kShorter's, fitted once here: retimed below as FitPath would, and
    // by the carry timing from the path itself, not from the free motion's timing of it.
    const bool optimal = timing == PathTiming::kTimeOptimal;
    auto path = FitPath(plan.phases[k].waypoints, limits, optimal ? PathTiming::kShorter : timing);
    if (!path.ok()) return PhaseError(plan.phases[k].name, path.error());
    Expected<QuinticTrajectory> fit = path;
    if (optimal)
      if (auto retimed = TimeOptimalTrajectory(path.value(), limits); retimed.ok()) fit = std::move(retimed);
    double slowdown = 1;
    if (plan.phases[k].carrying && carry_timing) {
      auto carry = carry_timing(path.value());
      if (!carry.ok()) return PhaseError(plan.phases[k].name, carry.error());
      if (fit.value().duration() > 0) slowdown = carry.value().duration() / fit.value().duration();
      fit = std::move(carry);
    }
    out.slowdowns.push_back(slowdown);
    const SampledTrajectory s = Sample(fit.value(), period_s);
    for (size_t i = out.samples.q.empty() ? 0 : 1; i < s.q.size(); ++i) {
      out.samples.q.push_back(s.q[i]);
      out.samples.qd.push_back(s.qd[i]);
      out.samples.qdd.push_back(s.qdd[i]);
      out.phase_of_sample.push_back(static_cast<int>(k));
    }
    out.phases.push_back(std::move(fit).value());
  }
  return out;
}

}  // namespace restock
