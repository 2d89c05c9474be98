#include "core/kinematics/inverse_kinematics.h"

#include <nlopt.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/common/budget.h"
#include "core/geometry/mesh.h"

namespace restock {
namespace {

// Pose error [position; rotation vector] taking the current frame pose to the target, in the base.
Eigen::Matrix<double, 6, 1> PoseError(const Pose& X, const Pose& X_target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_target.translation() - X.translation();
  const Eigen::AngleAxisd aa(X_target.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

struct Attempt {
  bool solved = false;
  VecX q;
  double position_error = std::numeric_limits<double>::infinity();
  double rotation_error = std::numeric_limits<double>::infinity();
};

class Solver {
 public:
  Solver(const SerialChain& chain, int frame, const Pose& target, const IkOptions& o)
      : chain_(chain), frame_(frame), target_(target), o_(o) {}

  Attempt Judge(const VecX& q) const {
    const auto e = PoseError(ForwardKinematics(chain_, q, frame_), target_);
    Attempt a;
    a.q = q;
    a.position_error = e.head<3>().norm();
    a.rotation_error = e.tail<3>().norm();
    a.solved = a.position_error <= o_.position_tolerance_m && a.rotation_error <= o_.rotation_tolerance_rad &&
               chain_.WithinLimits(q, 1e-12);
    return a;
  }

  // Damped Newton steps clamped to the limits (KDL's NR_JL, with damping for singular poses).
  Attempt Newton(VecX q) const {
    for (int it = 0; it < o_.iterations_per_attempt; ++it) {
      const auto e = PoseError(ForwardKinematics(chain_, q, frame_), target_);
      if (e.head<3>().norm() <= o_.position_tolerance_m && e.tail<3>().norm() <= o_.rotation_tolerance_rad) break;
      const Jacobian6 J = FrameJacobian(chain_, q, frame_);
      const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + 1e-10 * Eigen::Matrix<double, 6, 6>::Identity();
      const VecX dq = J.transpose() * JJt.ldlt().solve(e);
      const VecX next = chain_.Clamp(q + dq);
      if ((next - q).norm() < 1e-12) break;  // stuck against a limit or at a singularity
      q = next;
    }
    return Judge(q);
  }

  // SLSQP on the squared pose error within the joint limits (Trac-IK's SumSq objective).
  Attempt Sqp(VecX q) const {
    const int n = chain_.dof();
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    std::vector<double> lo(n), hi(n), x(q.data(), q.data() + n);
    for (int i = 0; i < n; ++i) {
      lo[i] = chain_.joints[i].lower;
      hi[i] = chain_.joints[i].upper;
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(&Solver::Objective, const_cast<Solver*>(this));
    opt.set_maxeval(o_.iterations_per_attempt);
    const double tol = std::min(o_.position_tolerance_m, o_.rotation_tolerance_rad);
    opt.set_stopval(0.25 * tol * tol);
    opt.set_xtol_abs(1e-12);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // NLopt reports round-off and forced stops as exceptions; x holds the last iterate.
    }
    for (int i = 0; i < n; ++i) q[i] = std::clamp(x[i], lo[i], hi[i]);
    return Judge(q);
  }

 private:
  static double Objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
    const Solver& s = *static_cast<const Solver*>(data);
    const VecX q = Eigen::Map<const VecX>(x.data(), static_cast<Eigen::Index>(x.size()));
    const auto e = PoseError(ForwardKinematics(s.chain_, q, s.frame_), s.target_);
    if (!grad.empty()) {
      // d(e)/dq = -J for the position; -J_w to first order for the rotation vector.
      const VecX g = -2.0 * FrameJacobian(s.chain_, q, s.frame_).transpose() * e;
      std::copy(g.data(), g.data() + g.size(), grad.begin());
    }
    return e.squaredNorm();
  }

  const SerialChain& chain_;
  int frame_;
  Pose target_;
  IkOptions o_;
};

// A random start inside the limits (unlimited joints within one turn).
VecX RandomStart(const SerialChain& chain, std::mt19937_64& rng) {
  VecX q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::isfinite(chain.joints[i].lower) ? chain.joints[i].lower : -M_PI;
    const double hi = std::isfinite(chain.joints[i].upper) ? chain.joints[i].upper : M_PI;
    q[i] = lo + UnitFromBits(rng()) * (hi - lo);
  }
  return q;
}

}  // namespace

double Manipulability(const SerialChain& chain, const VecX& q, int frame) {
  const Jacobian6 J = FrameJacobian(chain, q, frame);
  return std::sqrt(std::max(0.0, (J * J.transpose()).determinant()));
}

Expected<IkSolution> SolveIk(const SerialChain& chain, int frame, const Pose& X_BF_target, const VecX& q_seed,
                             const IkOptions& o) {
  if (q_seed.size() != chain.dof() || !q_seed.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "IK: the seed has " + std::to_string(q_seed.size()) +
                                                      " values (chain: " + std::to_string(chain.dof()) +
                                                      ") or a value that is not finite");
  if (frame < 0 || frame >= static_cast<int>(chain.frames.size()))
    return MakeError(ErrorCode::kInvalidArgument, "IK: frame index " + std::to_string(frame) + " is not on the chain");
  if (!X_BF_target.matrix().allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "IK: the target pose is not finite");
  if (o.max_attempts < 1 || o.iterations_per_attempt < 1 || !(o.position_tolerance_m > 0) ||
      !(o.rotation_tolerance_rad > 0))
    return MakeError(ErrorCode::kInvalidArgument, "IK: attempts, iterations and tolerances must be positive");
  if (!(o.max_time_s >= 0) || !std::isfinite(o.max_time_s))
    return MakeError(ErrorCode::kInvalidArgument, "IK: the time budget must be a finite number >= 0 s, got " +
                                                      std::to_string(o.max_time_s));
  const Budget budget = Budget::WallTime(o.max_time_s);  // zero: no budget
  bool timed_out = false;
  const Solver solver(chain, frame, X_BF_target, o);
  std::mt19937_64 rng(o.seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull);
  const VecX seed = chain.Clamp(q_seed);
  std::vector<std::pair<Attempt, std::string>> found;
  Attempt best;
  int attempts = 0, first_hit = -1;
  // Newton and SQP take turns: Newton from the seed, SQP from the seed, then both from random
  // starts; kSpeed stops at the first solution, the others look a little further.
  for (; attempts < o.max_attempts; ++attempts) {
    const bool newton = attempts % 2 == 0;
    const VecX start = attempts < 2 ? seed : RandomStart(chain, rng);
    Attempt a = newton ? solver.Newton(start) : solver.Sqp(start);
    if (a.position_error + a.rotation_error < best.position_error + best.rotation_error) best = a;
    if (a.solved) {
      found.emplace_back(a, newton ? "newton" : "sqp");
      if (first_hit < 0) first_hit = attempts;
      if (o.type == IkSolveType::kSpeed) break;
    }
    if (first_hit >= 0 && attempts - first_hit >= o.extra_attempts) break;
    if (budget.Exhausted()) {
      timed_out = true;
      break;
    }
  }
  const int used = std::min(attempts + 1, o.max_attempts);
  if (found.empty())
    return MakeError(ErrorCode::kNotFound,
                     "IK: no solution within " +
                         (timed_out ? "the " + std::to_string(o.max_time_s) + " s budget (" + std::to_string(used) +
                                          " attempts)"
                                    : std::to_string(o.max_attempts) + " attempts") +
                         " (closest: " +
                         std::to_string(best.position_error * 1000) + " mm, " +
                         std::to_string(best.rotation_error * 180 / M_PI) + " deg from the target)");
  size_t pick = 0;
  for (size_t k = 1; k < found.size(); ++k) {
    const VecX& q = found[k].first.q;
    if (o.type == IkSolveType::kDistance && (q - seed).norm() < (found[pick].first.q - seed).norm()) pick = k;
    if (o.type == IkSolveType::kManipulation &&
        Manipulability(chain, q, frame) > Manipulability(chain, found[pick].first.q, frame))
      pick = k;
  }
  IkSolution s;
  s.q = found[pick].first.q;
  s.position_error_m = found[pick].first.position_error;
  s.rotation_error_rad = found[pick].first.rotation_error;
  s.attempts = used;
  s.solver = found[pick].second;
  return s;
}

Expected<SerialChain> WithVirtualLimits(const SerialChain& chain, const VecX& q_current,
                                        const std::vector<std::string>& joints) {
  if (q_current.size() != chain.dof() || !q_current.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "virtual limits: the current configuration has " +
                                                      std::to_string(q_current.size()) + " values for " +
                                                      std::to_string(chain.dof()) + " joints, or a NaN");
  SerialChain out = chain;
  for (const auto& name : joints) {
    auto it = std::find_if(out.joints.begin(), out.joints.end(), [&](const ChainJoint& j) { return j.name == name; });
    if (it == out.joints.end())
      return MakeError(ErrorCode::kNotFound, "virtual limits: no joint '" + name + "' on the chain");
    const double q = q_current[it - out.joints.begin()];
    if (q >= 0) it->lower = std::max(it->lower, 0.0);
    else it->upper = std::min(it->upper, 0.0);
  }
  return out;
}

}  // namespace restock
