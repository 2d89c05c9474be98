#include "core/kinematics/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace restock {
namespace {

// Chains typed from a table for core's own tests (the MJCF reader has its own tests in sim/):
// a 7-DOF arm with an SIA-like layout and a 6-DOF arm with UR-like offsets.
SerialChain Chain(const std::vector<std::pair<Vec3, Vec3>>& offsets_axes, const Vec3& tip, double limit) {
  SerialChain c;
  c.base = "base";
  int k = 0;
  for (const auto& [offset, axis] : offsets_axes) {
    ChainJoint j;
    j.name = "j" + std::to_string(++k);
    j.X_PJ.translation() = offset;
    j.axis_J = axis.normalized();
    j.lower = -limit;
    j.upper = limit;
    c.joints.push_back(j);
  }
  Pose X = Pose::Identity();
  X.translation() = tip;
  c.frames.push_back({"tip", c.dof() - 1, X});
  return c;
}

SerialChain SevenDof() {
  return Chain({{Vec3(0, 0, 0.31), Vec3::UnitZ()}, {Vec3::Zero(), Vec3::UnitY()}, {Vec3(0, 0, 0.27), Vec3::UnitZ()},
                {Vec3(0.085, 0, 0), -Vec3::UnitY()}, {Vec3(0.27, 0, 0.06), -Vec3::UnitX()}, {Vec3::Zero(), -Vec3::UnitY()},
                {Vec3(0.134, 0, 0), -Vec3::UnitX()}},
               Vec3(0.126, 0, 0), 2.9);
}

SerialChain SixDof() {
  return Chain({{Vec3(0, 0, 0.089), Vec3::UnitZ()}, {Vec3(0, 0.136, 0), Vec3::UnitY()}, {Vec3(0, -0.12, 0.425), Vec3::UnitY()},
                {Vec3(0, 0, 0.392), Vec3::UnitY()}, {Vec3(0, 0.093, 0), Vec3::UnitZ()}, {Vec3(0, 0, 0.095), Vec3::UnitY()}},
               Vec3(0, 0.082, 0), 6.2);
}

VecX RandomQ(const SerialChain& c, std::mt19937_64& rng, double scale = 1.0) {
  VecX q(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    std::uniform_real_distribution<double> u(c.joints[i].lower * scale, c.joints[i].upper * scale);
    q[i] = u(rng);
  }
  return q;
}

// A TCP pose 3 m out: beyond the reach of both test arms.
Pose OutOfReach() {
  Pose X = Pose::Identity();
  X.translation() = Vec3(3, 0, 0);
  return X;
}

class IkRoundTripTest : public ::testing::TestWithParam<int> {};

// Poses of random configurations are reached again from a random seed, within tolerance and
// within the limits; all but a handful of 200 (Trac-IK reports 99.7% on 7-DOF arms).
TEST_P(IkRoundTripTest, ReachesPosesOfRandomConfigurations) {
  const SerialChain c = GetParam() == 7 ? SevenDof() : SixDof();
  std::mt19937_64 rng(GetParam());
  int solved = 0;
  constexpr int kTrials = 200;
  for (int t = 0; t < kTrials; ++t) {
    const Pose target = ForwardKinematics(c, RandomQ(c, rng), 0);
    IkOptions o;
    o.seed = t;
    const auto r = SolveIk(c, 0, target, RandomQ(c, rng), o);
    if (!r.ok()) continue;
    ++solved;
    const Pose reached = ForwardKinematics(c, r.value().q, 0);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-5 + 1e-12);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(), 1e-5 + 1e-12);
    EXPECT_TRUE(c.WithinLimits(r.value().q, 1e-12));
  }
  EXPECT_GE(solved, kTrials - 2) << solved << " of " << kTrials;
}

INSTANTIATE_TEST_SUITE_P(Arms, IkRoundTripTest, ::testing::Values(7, 6),
                         [](const ::testing::TestParamInfo<int>& i) { return std::to_string(i.param) + "dof"; });

TEST(IkTest, SameSeedSameAnswerAndDistanceStaysNearTheSeed) {
  const SerialChain c = SevenDof();
  std::mt19937_64 rng(3);
  for (int t = 0; t < 20; ++t) {
    const VecX q_goal = RandomQ(c, rng), seed = RandomQ(c, rng);
    const Pose target = ForwardKinematics(c, q_goal, 0);
    IkOptions speed;
    speed.seed = 5;
    const auto a = SolveIk(c, 0, target, seed, speed), b = SolveIk(c, 0, target, seed, speed);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.value().q, b.value().q);  // bitwise
    IkOptions distance = speed;
    distance.type = IkSolveType::kDistance;
    const auto d = SolveIk(c, 0, target, seed, distance);
    ASSERT_TRUE(d.ok());
    // The distance solution is picked among a superset of what speed stops at.
    EXPECT_LE((d.value().q - seed).norm(), (a.value().q - seed).norm() + 1e-12);
  }
}

// The paper's virtual limits: with S, E and T held on the side of zero the arm is on, targets
// around the current pose are reached without any of them crossing zero, from any seed.
TEST(IkTest, VirtualLimitsKeepTargetsFreeOfReconfiguration) {
  const SerialChain c = SevenDof();
  VecX q0(7);
  q0 << 0.4, 0.5, -0.6, -0.8, 0.3, 0.7, 0.9;
  const auto limited = WithVirtualLimits(c, q0, {"j1", "j3", "j7"});
  ASSERT_TRUE(limited.ok());
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0, 0.15);
  int solved = 0;
  for (int t = 0; t < 50; ++t) {
    VecX q_goal = q0;
    for (int i = 0; i < 7; ++i) q_goal[i] += n(rng);
    q_goal[0] = std::abs(q_goal[0]);   // keep the goal itself on the same sides
    q_goal[2] = -std::abs(q_goal[2]);
    q_goal[6] = std::abs(q_goal[6]);
    IkOptions o;
    o.seed = t;
    const auto r = SolveIk(limited.value(), 0, ForwardKinematics(c, q_goal, 0), RandomQ(limited.value(), rng), o);
    if (!r.ok()) continue;
    ++solved;
    EXPECT_GE(r.value().q[0], 0);
    EXPECT_LE(r.value().q[2], 0);
    EXPECT_GE(r.value().q[6], 0);
  }
  EXPECT_GE(solved, 48);
  EXPECT_DOUBLE_EQ(limited.value().joints[0].lower, 0.0);
  EXPECT_DOUBLE_EQ(limited.value().joints[2].upper, 0.0);
  EXPECT_DOUBLE_EQ(limited.value().joints[1].lower, c.joints[1].lower);  // L is left alone
  EXPECT_FALSE(WithVirtualLimits(c, q0, {"elbow"}).ok());
}

TEST(IkTest, UnreachableAndBadRequestsAreNamed) {
  const SerialChain c = SixDof();
  const Pose far = OutOfReach();
  IkOptions o;
  o.max_attempts = 20;
  const auto r = SolveIk(c, 0, far, VecX::Zero(6), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_NE(r.error().message.find("closest"), std::string::npos);
  EXPECT_EQ(SolveIk(c, 0, far, VecX::Zero(5)).error().code, ErrorCode::kInvalidArgument);
  VecX nan = VecX::Zero(6);
  nan[3] = std::nan("");
  EXPECT_EQ(SolveIk(c, 0, far, nan).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(SolveIk(c, 4, far, VecX::Zero(6)).error().code, ErrorCode::kInvalidArgument);
  o.max_time_s = -1;
  EXPECT_EQ(SolveIk(c, 0, far, VecX::Zero(6), o).error().code, ErrorCode::kInvalidArgument);
}

// The time budget is checked after every attempt: one already spent stops the search after its
// first attempt, and the error says which budget ran out; without a budget the count bounds it.
TEST(IkTest, TimeBudgetStopsTheSearchAfterTheAttemptThatSpentIt) {
  const SerialChain c = SixDof();
  IkOptions o;
  o.max_attempts = 1000000;
  o.max_time_s = 1e-12;  // spent before the first attempt ends
  const auto r = SolveIk(c, 0, OutOfReach(), VecX::Zero(6), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_NE(r.error().message.find("s budget (1 attempts)"), std::string::npos) << r.error().message;
  // A reachable pose is still solved when its first attempt succeeds, budget or not.
  std::mt19937_64 rng(3);
  const VecX q = RandomQ(c, rng, 0.5);
  const auto hit = SolveIk(c, 0, ForwardKinematics(c, q, 0), q, o);
  ASSERT_TRUE(hit.ok()) << hit.error().message;
  EXPECT_EQ(hit.value().attempts, 1);
}

}  // namespace
}  // namespace restock
