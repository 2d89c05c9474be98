// OMPL translation unit.
#include "core/planning/ompl_planners.h"

#include "core/common/wall_clock.h"
#include "core/planning/joint_path.h"

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/config.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace restock {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Projection onto the first (up to three) joints for the KPIECE family and SBL. Debian's OMPL
// 1.5.2 is built with assertions, and its default projections trip an Eigen resize assertion on
// Eigen 3.4 (ompl/ompl#915); the first joints carry most of an arm's motion anyway.
class LeadingJointsProjection : public ob::ProjectionEvaluator {
 public:
  explicit LeadingJointsProjection(const ob::StateSpacePtr& space)
      : ob::ProjectionEvaluator(space), dims_(std::min(3u, space->getDimension())) {}
  unsigned int getDimension() const override { return dims_; }
  void defaultCellSizes() override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    cellSizes_.resize(dims_);
    for (unsigned i = 0; i < dims_; ++i) cellSizes_[i] = (b.high[i] - b.low[i]) / 20.0;  // ours
  }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const auto* r = state->as<ob::RealVectorStateSpace::StateType>();
    for (unsigned i = 0; i < dims_; ++i) projection[i] = r->values[i];
  }

 private:
  unsigned dims_;
};

template <typename Planner>
ob::PlannerPtr WithProjection(const ob::SpaceInformationPtr& si) {
  auto planner = std::make_shared<Planner>(si);
  planner->setProjectionEvaluator(std::make_shared<LeadingJointsProjection>(si->getStateSpace()));
  return planner;
}

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "BKPIECE") return WithProjection<og::BKPIECE1>(si);
  if (name == "EST") return std::make_shared<og::EST>(si);
  if (name == "KPIECE") return WithProjection<og::KPIECE1>(si);
  if (name == "LBKPIECE") return WithProjection<og::LBKPIECE1>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRT") return std::make_shared<og::RRT>(si);
  if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (name == "SBL") return WithProjection<og::SBL>(si);
  if (name == "TRRT") return std::make_shared<og::TRRT>(si);
  return nullptr;
}

VecX ToVec(const ob::State* s, int n) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  VecX q(n);
  for (int i = 0; i < n; ++i) q[i] = r->values[i];
  return q;
}

// Motions checked as the benchmark's judge checks them: states at most `step` apart on every
// joint (OMPL's default steps by a fraction of the space's extent, about 14x coarser on the
// SIA5F), and none once the budget is used up, so a planner stops within one state check.
class MaxStepMotionValidator : public ob::MotionValidator {
 public:
  MaxStepMotionValidator(const ob::SpaceInformationPtr& si, double step, Budget budget)
      : ob::MotionValidator(si), step_(step), budget_(budget) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> last(nullptr, 0.0);
    return checkMotion(s1, s2, last);
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const int n = static_cast<int>(si_->getStateDimension());
    const int steps = StepsBetween(ToVec(s1, n), ToVec(s2, n), step_);
    ob::State* q = si_->allocState();
    bool ok = true;
    int j = 1;
    for (; j <= steps && ok; ++j) {
      si_->getStateSpace()->interpolate(s1, s2, double(j) / steps, q);
      ok = !budget_.Exhausted() && si_->isValid(q);
    }
    si_->freeState(q);
    if (ok) {
      ++valid_;
      return true;
    }
    last.second = double(j - 2) / steps;  // the last state that passed (j is one past the failure)
    if (last.first) si_->getStateSpace()->interpolate(s1, s2, last.second, last.first);
    ++invalid_;
    return false;
  }

 private:
  double step_;
  Budget budget_;
};

Status CheckProblem(const OmplProblem& p) {
  const int n = static_cast<int>(p.start.size());
  if (n == 0 || p.goal.size() != n || p.lower.size() != n || p.upper.size() != n || !p.start.allFinite() ||
      !p.goal.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "OMPL: start, goal and limits must have the same finite size");
  if (!p.valid) return MakeError(ErrorCode::kInvalidArgument, "OMPL: no validity test");
  if (!(p.step_rad > 0) || !std::isfinite(p.step_rad))
    return MakeError(ErrorCode::kInvalidArgument, "OMPL: step_rad must be positive, not " + std::to_string(p.step_rad));
  if (!p.valid(p.start)) return MakeError(ErrorCode::kInvalidArgument, "OMPL: the start is in collision");
  if (!p.valid(p.goal)) return MakeError(ErrorCode::kInvalidArgument, "OMPL: the goal is in collision");
  return Status::Ok();
}

// The problem's space, validity test and motion validator; the start and goal set.
std::unique_ptr<og::SimpleSetup> MakeSetup(const OmplProblem& p, const Budget& budget) {
  const int n = static_cast<int>(p.start.size());
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, p.lower[i]);
    bounds.setHigh(i, p.upper[i]);
  }
  space->setBounds(bounds);
  auto ss = std::make_unique<og::SimpleSetup>(space);
  const std::function<bool(const VecX&)> valid = p.valid;
  // Every state OMPL checks, in motions or on its own, is one query of the budget; none is
  // tested once it is used up (PRM's roadmap thread races the main one for the last queries).
  ss->setStateValidityChecker(
      [valid, n, budget](const ob::State* s) { return budget.TrySpend() && valid(ToVec(s, n)); });
  const ob::SpaceInformationPtr& si = ss->getSpaceInformation();
  si->setMotionValidator(std::make_shared<MaxStepMotionValidator>(si, p.step_rad, budget));
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[i] = p.start[i];
    goal[i] = p.goal[i];
  }
  ss->setStartAndGoalStates(start, goal);
  return ss;
}

std::vector<VecX> Waypoints(og::PathGeometric& path, int n) {
  std::vector<VecX> q;
  for (const ob::State* s : path.getStates()) q.push_back(ToVec(s, n));
  return q;
}

}  // namespace

const std::vector<std::string>& OmplPlannerNames() {
  static const std::vector<std::string> names = {"BKPIECE", "EST",     "KPIECE", "LBKPIECE", "PRM", "PRMstar",
                                                 "RRTConnect", "RRT", "RRTstar", "SBL",      "TRRT"};
  return names;
}

std::string OmplVersion() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

void SeedOmpl(uint64_t seed) {
  // OMPL 1.5 restarts its seed sequence from the new seed even once generation has begun, but
  // logs an error saying it may not: silenced, since restarting it is the point.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed & 0xffffffffu) | 1u);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

Expected<OmplResult> PlanOmpl(const std::string& name, const OmplProblem& p, const OmplOptions& o) {
  const auto t0 = WallClock::now();
  if (!o.budget.limited()) return MakeError(ErrorCode::kInvalidArgument, "OMPL: the budget has no limit");
  const Budget& budget = o.budget;
  if (Status s = CheckProblem(p); !s.ok()) return s.error();
  SeedOmpl(o.seed);  // before the planner and its samplers draw their seeds
  const int n = static_cast<int>(p.start.size());
  auto ss = MakeSetup(p, budget);
  const ob::SpaceInformationPtr& si = ss->getSpaceInformation();
  const ob::PlannerPtr planner = MakePlanner(name, si);
  if (!planner) {
    std::string known;
    for (const auto& k : OmplPlannerNames()) known += (known.empty() ? "" : ", ") + k;
    return MakeError(ErrorCode::kInvalidArgument, "OMPL: no planner '" + name + "' (known: " + known + ")");
  }
  ss->setPlanner(planner);
  if (o.stop_at_first_solution) {
    // The anytime planners (PRM*, RRT*) report a solution only once their objective is met:
    // any path's length meets an infinite threshold, so they stop at their first.
    auto length = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    length->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    ss->setOptimizationObjective(length);
  }
  ss->setup();
  OmplResult result;
  ob::PlannerTerminationCondition ptc([budget] { return budget.Exhausted(); });
  if (o.stop_at_first_solution) {
    ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(ss->getProblemDefinition()));
  }
  const ob::PlannerStatus status = ss->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return MakeError(ErrorCode::kNotFound, "OMPL " + name + ": no solution within " + budget.Describe() + " (" +
                                               status.asString() + ")");
  og::PathGeometric& path = ss->getSolutionPath();
  result.solved_s = SecondsSince(t0);
  result.path = Waypoints(path, n);
  return result;
}

}  // namespace restock
