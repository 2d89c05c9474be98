// OMPL translation unit.
#include "core/planning/ompl_planners.h"

#include <ompl/base/ProjectionEvaluator.h>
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
#include <mutex>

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

}  // namespace

const std::vector<std::string>& OmplPlannerNames() {
  static const std::vector<std::string> names = {"BKPIECE", "EST",     "KPIECE", "LBKPIECE", "PRM", "PRMstar",
                                                 "RRTConnect", "RRT", "RRTstar", "SBL",      "TRRT"};
  return names;
}

void SeedOmpl(uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed & 0xffffffffu) | 1u);
  });
}

Expected<std::vector<VecX>> PlanOmpl(const std::string& name, const OmplProblem& p, const OmplOptions& o) {
  const int n = static_cast<int>(p.start.size());
  if (n == 0 || p.goal.size() != n || p.lower.size() != n || p.upper.size() != n || !p.start.allFinite() ||
      !p.goal.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "OMPL: start, goal and limits must have the same finite size");
  if (!p.valid) return MakeError(ErrorCode::kInvalidArgument, "OMPL: no validity test");
  if (!p.valid(p.start)) return MakeError(ErrorCode::kInvalidArgument, "OMPL: the start is in collision");
  if (!p.valid(p.goal)) return MakeError(ErrorCode::kInvalidArgument, "OMPL: the goal is in collision");
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, p.lower[i]);
    bounds.setHigh(i, p.upper[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&](const ob::State* s) { return p.valid(ToVec(s, n)); });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(p.check_resolution);
  const ob::PlannerPtr planner = MakePlanner(name, ss.getSpaceInformation());
  if (!planner) {
    std::string known;
    for (const auto& k : OmplPlannerNames()) known += (known.empty() ? "" : ", ") + k;
    return MakeError(ErrorCode::kInvalidArgument, "OMPL: no planner '" + name + "' (known: " + known + ")");
  }
  ss.setPlanner(planner);
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[i] = p.start[i];
    goal[i] = p.goal[i];
  }
  ss.setStartAndGoalStates(start, goal);
  const ob::PlannerStatus status = ss.solve(o.time_limit_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return MakeError(ErrorCode::kNotFound, "OMPL " + name + ": no solution in " + std::to_string(o.time_limit_s) +
                                               " s (" + status.asString() + ")");
  if (o.simplify) ss.simplifySolution();
  std::vector<VecX> path;
  for (const ob::State* s : ss.getSolutionPath().getStates()) path.push_back(ToVec(s, n));
  return path;
}

}  // namespace restock
