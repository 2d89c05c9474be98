#include "core/planning/joint_planners.h"

#include <algorithm>
#include <functional>
#include <cmath>

#include "core/kinematics/inverse_kinematics.h"

namespace restock {
namespace {

void ChainLimits(const SerialChain& chain, VecX& lower, VecX& upper) {
  lower.resize(chain.dof());
  upper.resize(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    lower[i] = chain.joints[i].lower;
    upper[i] = chain.joints[i].upper;
  }
}

}  // namespace

Expected<std::vector<VecX>> StraightTcpPath(const CollisionWorld& world, const VecX& start, const VecX& goal,
                                            int points) {
  const SerialChain& chain = world.chain();
  if (chain.frames.empty()) return MakeError(ErrorCode::kInvalidArgument, "via points: the chain has no frame");
  const Pose Xs = ForwardKinematics(chain, start, 0), Xg = ForwardKinematics(chain, goal, 0);
  const Eigen::Quaterniond qs(Xs.linear()), qg(Xg.linear());
  IkOptions o;
  o.type = IkSolveType::kDistance;
  std::vector<VecX> via;
  for (int k = 1; k <= points; ++k) {
    const double t = double(k) / (points + 1);
    Pose X = Pose::Identity();
    X.linear() = qs.slerp(t, qg).toRotationMatrix();
    X.translation() = (1 - t) * Xs.translation() + t * Xg.translation();
    // Seeded on the joint-space line, so the arm keeps its posture along the way.
    auto ik = SolveIk(chain, 0, X, chain.Clamp((1 - t) * start + t * goal), o);
    if (ik.ok()) via.push_back(ik.value().q);  // a point out of reach is left out
  }
  if (via.empty()) return MakeError(ErrorCode::kNotFound, "via points: the TCP's straight line is out of reach");
  return via;
}

Expected<std::vector<VecX>> RaisedPath(const CollisionWorld& world, const VecX& start, const VecX& goal, double rise_m) {
  const SerialChain& chain = world.chain();
  if (chain.frames.empty()) return MakeError(ErrorCode::kInvalidArgument, "via points: the chain has no frame");
  const Pose Xs = ForwardKinematics(chain, start, 0), Xg = ForwardKinematics(chain, goal, 0);
  const Vec3 ps = Xs.translation(), pg = Xg.translation();
  const double top = std::max(ps.z(), pg.z()) + rise_m;
  // Straight up from the start, then about the base's z axis half the way the first joint turns,
  // at the mean radius, its orientation turned likewise.
  const double turn = goal[0] - start[0];
  const double angle = std::atan2(ps.y(), ps.x()) + 0.5 * turn;
  const double radius = 0.5 * (ps.head<2>().norm() + pg.head<2>().norm());
  Pose up = Xs;
  up.translation().z() = top;
  Pose mid = Pose::Identity();
  mid.linear() = Eigen::AngleAxisd(0.5 * turn, Vec3::UnitZ()).toRotationMatrix() * Xs.linear();
  mid.translation() = Vec3(radius * std::cos(angle), radius * std::sin(angle), top);
  IkOptions o;
  o.type = IkSolveType::kDistance;
  std::vector<VecX> via;
  VecX seed = start;
  for (const Pose& X : {up, mid}) {
    auto ik = SolveIk(chain, 0, X, seed, o);
    if (!ik.ok()) return ik.error();
    if (world.Check(ik.value().q).colliding)
      return MakeError(ErrorCode::kNotFound, "via points: a raised via point collides");
    via.push_back(ik.value().q);
    seed = chain.Clamp(0.5 * (ik.value().q + goal));
  }
  return via;
}

std::vector<std::string> JointPlannerNames() {
  std::vector<std::string> names = {"STOMP"};
  for (const auto& n : OmplPlannerNames()) names.push_back(n);
  return names;
}

Status CheckPlannerName(const std::string& name) {
  const std::vector<std::string> known = JointPlannerNames();
  if (std::find(known.begin(), known.end(), name) != known.end()) return Status::Ok();
  std::string list;
  for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
  return MakeError(ErrorCode::kNotFound, "planner '" + name + "' is not one of " + list);
}

Expected<JointPlanner> MakeJointPlanner(const std::string& name, const CollisionWorld& world,
                                        const JointPlannerOptions& options) {
  const CollisionWorld* w = &world;
  if (name == "STOMP") {
    const StompConfig config = options.stomp;
    const std::vector<double> rises = options.stomp_via_rises_m;
    return JointPlanner([w, config, rises](const VecX& start, const VecX& goal) -> Expected<std::vector<VecX>> {
      StompProblem p;
      p.start = start;
      p.goal = goal;
      ChainLimits(w->chain(), p.lower, p.upper);
      // Pairs farther apart than twice the margin cost nothing: skip their distance queries.
      const double cap = 2 * config.clearance_margin_m;
      p.clearance = [w, cap](const VecX& q) { return w->Clearance(q, cap).clearance_m; };
      // Initial trajectories in turn, each with an equal share of the iterations: the straight
      // joint line, the TCP's straight line, then lifted paths (STOMP refines well but does not
      // escape a start deep inside obstacles).
      std::vector<std::function<Expected<std::vector<VecX>>()>> starts = {
          [] { return Expected<std::vector<VecX>>(std::vector<VecX>{}); },
          [&] { return StraightTcpPath(*w, start, goal, 3); }};
      for (double rise : rises) starts.push_back([&, rise] { return RaisedPath(*w, start, goal, rise); });
      StompConfig share = config;
      share.max_iterations = std::max(1, config.max_iterations / static_cast<int>(starts.size()));
      Expected<StompResult> r = MakeError(ErrorCode::kNotFound, "STOMP: no initial trajectory");
      for (size_t k = 0; k < starts.size(); ++k) {
        auto via = starts[k]();
        if (!via.ok()) continue;
        p.via = via.value();
        share.seed = config.seed + k;
        r = PlanStomp(p, share);
        if (r.ok() || r.error().code != ErrorCode::kNotFound) break;
      }
      if (!r.ok()) return r.error();
      return std::move(r).value().waypoints;
    });
  }
  if (Status s = CheckPlannerName(name); !s.ok()) return s.error();
  const OmplOptions ompl = options.ompl;
  const double margin = options.ompl_margin_m;
  return JointPlanner([w, name, ompl, margin](const VecX& start, const VecX& goal) -> Expected<std::vector<VecX>> {
    OmplProblem p;
    p.start = start;
    p.goal = goal;
    ChainLimits(w->chain(), p.lower, p.upper);
    // A state is valid with `margin` to spare, so that what passes between OMPL's motion checks
    // does not graze; within 0.05 rad of the start or goal (which may lie closer) only a
    // collision makes it invalid.
    p.valid = [w, margin, start, goal](const VecX& q) {
      const bool near_end = (q - start).cwiseAbs().maxCoeff() < 0.05 || (q - goal).cwiseAbs().maxCoeff() < 0.05;
      if (margin <= 0 || near_end) return !w->Check(q).colliding;
      const CollisionReport r = w->Clearance(q, margin);
      return !r.colliding && r.clearance_m >= margin;
    };
    return PlanOmpl(name, p, ompl);
  });
}

}  // namespace restock
