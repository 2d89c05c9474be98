#include "core/planning/task_planner.h"

#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/stomp.h"

#include <cmath>

namespace restock {
namespace {

Pose Shifted(const Pose& X, const Vec3& d_B) {
  Pose out = X;
  out.translation() += d_B;
  return out;
}

Error PhaseError(const std::string& phase, const Error& e) { return MakeError(e.code, phase + ": " + e.message); }

}  // namespace

Expected<TaskPlan> PlanTask(CollisionWorld& world, const TaskRequest& r, const JointPlanner& planner,
                            const GraspPlannerConfig& grasp_config) {
  const SerialChain& chain = world.chain();
  if (r.q_start.size() != chain.dof() || !r.q_start.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "task: the start has " + std::to_string(r.q_start.size()) +
                                                      " joint values for " + std::to_string(chain.dof()));
  auto clear = [&](const VecX& q) { return world.Clearance(q, 0.05).clearance_m; };
  IkOptions ik;
  ik.type = IkSolveType::kDistance;
  // IK near a seed, collision-free: the seed as given, then turned so the first joint faces the
  // target (reaching behind the robot from a pose facing the tray folds the arm onto itself
  // otherwise), each with a few IK streams (ours).
  auto solve = [&](const Pose& X, const VecX& seed) -> Expected<VecX> {
    VecX facing = seed;
    facing[0] = std::atan2(X.translation().y(), X.translation().x());
    facing = chain.Clamp(facing);
    std::string why = "no IK solution";
    for (const VecX& s0 : {seed, facing})
      for (uint64_t stream = 1; stream <= 4; ++stream) {
        IkOptions o = ik;
        o.seed = stream;
        auto s = SolveIk(chain, r.tcp_frame, X, s0, o);
        if (!s.ok()) {
          why = s.error().message;
          continue;
        }
        const CollisionReport c = world.Check(s.value().q);
        if (!c.colliding) return s.value().q;
        why = "the IK solutions collide (" + c.robot_part + " with " + c.other + ")";
      }
    return MakeError(ErrorCode::kNotFound, why);
  };
  // A straight joint move, checked densely.
  auto straight = [&](const std::string& phase, const VecX& a, const VecX& b) -> Expected<TaskPhase> {
    const double d = MinClearanceAlong({a, b}, clear, r.check_step_rad);
    if (d <= 0) return MakeError(ErrorCode::kNotFound, phase + ": the straight move collides");
    return TaskPhase{phase, {a, b}};
  };

  TaskPlan plan;
  // Grasp: the first grasp frame whose pre-grasp and grasp the IK reaches without collision.
  VecX q_pre, q_grasp;
  auto grasp = PlanGrasp(r.product, r.X_BO_product, [&](const Pose& X_BG) {
    const Vec3 back = -r.approach_m * X_BG.linear().col(0);
    auto pre = solve(Shifted(X_BG, back), r.q_start);
    if (!pre.ok()) return false;
    auto at = solve(X_BG, pre.value());
    if (!at.ok()) return false;
    q_pre = pre.value();
    q_grasp = at.value();
    return true;
  }, grasp_config);
  if (!grasp.ok()) return PhaseError("pre-grasp", grasp.error());
  plan.grasp = grasp.value();

  auto to_pre = planner(r.q_start, q_pre);
  if (!to_pre.ok()) return PhaseError("pre-grasp", to_pre.error());
  plan.phases.push_back({"pre-grasp", to_pre.value()});
  auto in = straight("grasp", q_pre, q_grasp);
  if (!in.ok()) return in.error();
  plan.phases.push_back(in.value());

  // Manipulation: attach, lift, carry to the pre-place pose, with the product as held.
  const Pose X_BT_grasp = ForwardKinematics(chain, q_grasp, r.tcp_frame);
  const Pose X_TO = X_BT_grasp.inverse() * r.X_BO_product;  // product in the TCP frame, as held
  CollisionShape held;
  held.type = CollisionShape::Type::kBox;
  held.size = r.product.bounds.sizes();
  held.X_FS = X_TO;
  held.X_FS.translation() += X_TO.linear() * r.product.bounds.center();
  held.name = "carried " + r.product.label;
  // The TCP at the place: approach frame (x along the final move, z up), so the product, upright
  // in the grasp, stands upright with its base centre over the place point.
  Vec3 approach_place = r.place_approach_B;
  approach_place.z() = 0;
  if (approach_place.norm() < 1e-9)
    return MakeError(ErrorCode::kInvalidArgument, "release: the place approach direction is not horizontal");
  approach_place.normalize();
  Pose X_BT_place = ApproachFrame(Vec3::Zero(), approach_place);
  X_BT_place.translation() = r.place_point_B + Vec3(0, 0, r.place_height_m) - X_BT_place.linear() * X_TO.translation();
  auto q_lift = solve(Shifted(X_BT_grasp, Vec3(0, 0, r.lift_m)), q_grasp);
  if (!q_lift.ok()) return PhaseError("manipulation (lift)", q_lift.error());
  world.Attach(held, r.tcp_frame);
  auto q_preplace = solve(Shifted(X_BT_place, -r.approach_m * approach_place), q_lift.value());
  auto q_place = q_preplace.ok() ? solve(X_BT_place, q_preplace.value()) : Expected<VecX>(q_preplace.error());
  if (!q_place.ok()) {
    world.Detach();
    return PhaseError("release", q_place.error());
  }
  auto carry = planner(q_lift.value(), q_preplace.value());
  auto down = straight("release", q_preplace.value(), q_place.value());
  world.Detach();
  if (!carry.ok()) return PhaseError("manipulation", carry.error());
  if (!down.ok()) return down.error();
  std::vector<VecX> manipulation = {q_grasp};
  manipulation.insert(manipulation.end(), carry.value().begin(), carry.value().end());
  plan.phases.push_back({"manipulation", manipulation});
  plan.phases.push_back(down.value());
  // Retreat: back out along the approach, the product left on the shelf.
  auto q_retreat = solve(Shifted(X_BT_place, -r.approach_m * approach_place), q_place.value());
  if (!q_retreat.ok()) return PhaseError("retreat", q_retreat.error());
  auto out = straight("retreat", q_place.value(), q_retreat.value());
  if (!out.ok()) return out.error();
  plan.phases.push_back(out.value());
  return plan;
}

}  // namespace restock
