#include "core/control/executor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "tests/core/control/control_fixtures.h"

namespace restock {
namespace {

using testing::PlanarArm;


// A backend with an ideal arm (each set point reached within the cycle unless a joint is stuck, or
// `lag_cycles` later, as over a link), a gripper holding a product of `width` when squeezed,
// scripted proximity readings and faults.
class FakeBackend final : public RobotBackend {
 public:
  explicit FakeBackend(const SerialChain& chain) {
    for (const auto& j : chain.joints) info_.joints.push_back({j.name, j.lower, j.upper, j.max_velocity});
    info_.command_period_s = testing::kControlPeriod_s;
    info_.gripper_max_force_n = 40;
    for (int k = 1; k <= 4; ++k) {
      ProximityInfo p;
      p.name = p.frame = "prox" + std::to_string(k);  // the chain's sensor frames
      info_.proximity.push_back(p);
    }
    q_.assign(chain.dof(), 0.0);
    target_ = q_;
  }
  const BackendInfo& Info() const override { return info_; }
  BackendInfo& mutable_info() { return info_; }
  double Now() const override { return cycle * testing::kControlPeriod_s; }
  double CommandDelayS() const override {
    return claimed_delay_cycles >= 0 ? claimed_delay_cycles * testing::kControlPeriod_s : (lag_cycles + 1) * testing::kControlPeriod_s;
  }
  Expected<JointState> ReadJointState() override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    return JointState{Now(), q_, std::vector<double>(q_.size(), 0.0)};
  }
  Status SendJointCommand(const JointCommand& c) override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    if (cycle == reject_at && !rejected) {
      rejected = true;
      return MakeError(ErrorCode::kInvalidArgument, "fake rejects joint E");
    }
    if (Status s = ValidateJointCommand(info_, c, &target_); !s.ok()) return s;
    target_ = c.position_rad;
    commands.push_back(c.position_rad);
    return Status::Ok();
  }
  Expected<ProximityReading> ReadProximity() override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    ProximityReading r;
    r.distance_m = {0.3, 0.3, 0.3, 0.3};
    if (obstacle_from >= 0 && cycle >= obstacle_from && cycle < obstacle_to) {
      r.distance_m[1] = 0.04 + 1e-4 * (cycle % 3);  // a live sensor's reading is never bit-still
      r.in_range[1] = true;
    }
    return r;
  }
  Expected<GripperReading> ReadGripper() override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    // Force mode squeezes the product (or closes fully without one); opening mode stops the
    // fingers at the product and presses it with the opening loop's 2000 N/m spring.
    GripperReading g;
    g.stamp_s = Now();
    double fn = 0;
    if (gripper.mode == GripperCommand::Mode::kForce) {
      g.opening_m = width;
      fn = width > 0 ? gripper.force_n : 0;
    } else {
      g.opening_m = std::max(width, gripper.opening_m);
      if (gripper.opening_m >= info_.gripper_max_opening_m) g.opening_m += pushed_open_m;
      fn = width > gripper.opening_m ? 2000 * (width - gripper.opening_m) : 0;
    }
    for (auto& p : g.pads) {
      p.normal_force_n = fn;
      const bool supported = touchdown_at >= 0 && cycle >= touchdown_at;  // the shelf carries the weight
      p.tangential_force_n = fn > 0 ? (supported ? load_at_touchdown : Eigen::Vector2d(0, load_n)) : Eigen::Vector2d::Zero();
      p.torsional_moment_nm = nan_torsion ? std::nan("") : 0.0;
    }
    return g;
  }
  Status SendGripperCommand(const GripperCommand& c) override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    if (c.mode == GripperCommand::Mode::kOpening && c.opening_m > info_.gripper_max_opening_m)
      return MakeError(ErrorCode::kInvalidArgument, "fake gripper: opening beyond its range");
    gripper = c;
    gripper_log.push_back(c);
    return Status::Ok();
  }
  Expected<DepthFrame> CaptureDepth(const std::string&) override {
    return MakeError(ErrorCode::kUnavailable, "no cameras");
  }
  Expected<double> WaitForNextCycle() override {
    if (lost()) return MakeError(ErrorCode::kLinkLost, "fake link lost");
    in_flight_.push_back(target_);
    const std::vector<double> shown = in_flight_.front();
    if (static_cast<int>(in_flight_.size()) > lag_cycles) in_flight_.pop_front();
    for (size_t i = 0; i < q_.size(); ++i)
      if (static_cast<int>(i) != stuck_joint || cycle < stuck_from) q_[i] = shown[i];
    ++cycle;
    if (drop_at >= 0 && cycle >= drop_at) width = 0;
    return Now();
  }

  int cycle = 0;
  int touchdown_at = -1;  // from this cycle on the pads carry load_at_touchdown (resting on its support: none)
  Eigen::Vector2d load_at_touchdown = Eigen::Vector2d::Zero();
  int lose_at = -1, reject_at = -1, stuck_joint = -1, stuck_from = 0, drop_at = -1;
  int obstacle_from = -1, obstacle_to = -1;
  int lag_cycles = 0;             // a set point shows this many cycles late
  int claimed_delay_cycles = -1;  // what CommandDelayS says (-1: the truth, lag + 1)
  double width = 0.04, load_n = 0.8;
  double pushed_open_m = 0;  // fully open, a finger pushed open reads this much past the range
  bool nan_torsion = false, rejected = false;
  GripperCommand gripper;
  std::vector<std::vector<double>> commands;
  std::vector<GripperCommand> gripper_log;

 private:
  bool lost() const { return lose_at >= 0 && cycle >= lose_at; }
  BackendInfo info_;
  std::vector<double> q_, target_;
  std::deque<std::vector<double>> in_flight_;
};

// Five phases like the task's, each a short joint move; the product is carried in phases 2-3.
struct PlanFixture {
  SerialChain chain = PlanarArm();
  TaskPlan plan;
  TimedTaskPlan timed;
  PlanFixture() {
    const char* names[5] = {"pre-grasp", "grasp", "manipulation", "release", "retreat"};
    const bool carrying[5] = {false, false, true, true, false};
    VecX q = VecX::Zero(3);
    for (int p = 0; p < 5; ++p) {
      TaskPhase ph;
      ph.name = names[p];
      ph.carrying = carrying[p];
      ph.reaches_product = p == 1;  // as the task planner marks the grasp
      ph.sets_down = p == 3;        // and the release
      ph.waypoints.push_back(q);
      q += Eigen::Vector3d(0.3, -0.2, 0.1) * (p % 2 ? -1 : 1);
      ph.waypoints.push_back(q);
      plan.phases.push_back(ph);
    }
    MotionLimits limits;
    limits.max_velocity = VecX::Constant(3, 1.0);
    limits.max_acceleration = VecX::Constant(3, 2.0);
    timed = TimeTaskPlan(plan, limits, testing::kControlPeriod_s).value();
  }
};

ExecutorConfig NoReactive() {
  ExecutorConfig c;
  c.reactive = false;
  return c;
}

TEST(ExecutorTest, StreamsEverySetPointAndDrivesTheGripperByPhase) {
  PlanFixture f;
  FakeBackend b(f.chain);
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  ASSERT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  // Every sample is commanded once in order, plus holds at the plan's own points.
  size_t moves = 0;
  for (const auto& s : r.log) moves += s.action == "move";
  EXPECT_EQ(moves, f.timed.samples.q.size());
  EXPECT_LT(r.max_tracking_error_rad.maxCoeff(), 1e-12);  // the fake arm is ideal
  // Gripper: open first, closed under force while carrying, opened before the retreat.
  EXPECT_EQ(b.gripper_log.front().mode, GripperCommand::Mode::kOpening);
  EXPECT_EQ(b.gripper_log.front().opening_m, b.Info().gripper_max_opening_m);
  bool forced_in_carry = true, open_in_retreat = true;
  int closes = 0, releases = 0;
  for (size_t k = 0; k < r.log.size(); ++k) {
    const ExecutionSample& s = r.log[k];
    closes += s.action == "close";
    releases += s.action == "release";
    if (s.action == "move" && f.plan.phases[s.phase].carrying) forced_in_carry &= s.grip_command_n > 0;
    if (s.phase == 4 && s.action == "move") open_in_retreat &= s.grip_command_n == 0;
  }
  EXPECT_GT(closes, 0);
  EXPECT_EQ(releases, static_cast<int>(std::ceil(NoReactive().release_wait_s / testing::kControlPeriod_s)));
  EXPECT_TRUE(forced_in_carry);
  EXPECT_TRUE(open_in_retreat);
  EXPECT_EQ(b.gripper.mode, GripperCommand::Mode::kOpening);
  EXPECT_EQ(r.touchdown_s, -1);  // the load never left the pads before the place
  // The grasp force follows the static law on the fake's 0.8 N load: 1.1 x 0.8 / mu.
  size_t k3 = 0;
  while (!(r.log[k3].action == "move" && r.log[k3].phase == 3)) ++k3;
  const ExecutionSample& carry = r.log[k3];
  EXPECT_NEAR(carry.static_n, 1.1 * 0.8 / NoReactive().grasp.pad.mu, 1e-6);
}

TEST(ExecutorTest, ALostLinkStopsAndSaysSo) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.lose_at = 40;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kLinkLost);
  EXPECT_NE(r.message.find("fake link lost"), std::string::npos);
  EXPECT_EQ(static_cast<int>(r.log.size()), 40);  // every finished cycle kept
}

TEST(ExecutorTest, ARejectedCommandHoldsTheLastAcceptedSetPoint) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.reject_at = 25;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kCommandRejected);
  EXPECT_NE(r.message.find("joint E"), std::string::npos);
  ASSERT_GE(b.commands.size(), 2u);
  EXPECT_EQ(b.commands.back(), b.commands[b.commands.size() - 2]);  // held, not moved on
}

TEST(ExecutorTest, AStuckJointIsATrackingErrorNamingTheJoint) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.stuck_joint = 1;
  b.stuck_from = 5;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kTrackingError);
  EXPECT_NE(r.message.find("joint j1"), std::string::npos);
  EXPECT_GT(r.max_tracking_error_rad[1], NoReactive().max_tracking_error_rad);
  EXPECT_EQ(r.max_tracking_error_rad[0], 0);
  // The gripper was never opened after the stop: the last command is the one it had.
  EXPECT_EQ(b.gripper_log.size(), r.log.size() + 1);
}

// Over a link a reading shows a set point sent several cycles ago: judged against the set points
// the backend says it can show, an ideal arm lagging 200 ms tracks exactly; judged against the
// last one, as in-process, the same motion is a tracking error (the plan peaks near
// sqrt(a d) = 0.77 rad/s: 0.14 rad in the 180 ms between the two, past the 0.1 rad bound). A stuck
// joint is still caught behind the lag.
TEST(ExecutorTest, ALaggingLinkIsJudgedAgainstTheSetPointsItCanShow) {
  PlanFixture f;
  FakeBackend honest(f.chain);
  honest.lag_cycles = 10;
  const ExecutionResult r = ExecuteTaskPlan(honest, f.chain, f.plan, f.timed, NoReactive());
  ASSERT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  EXPECT_LT(r.max_tracking_error_rad.maxCoeff(), 1e-12);

  FakeBackend one_cycle(f.chain);
  one_cycle.lag_cycles = 10;
  one_cycle.claimed_delay_cycles = 1;
  const ExecutionResult old_rule = ExecuteTaskPlan(one_cycle, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(old_rule.stop, ExecutionStop::kTrackingError);

  FakeBackend stuck(f.chain);
  stuck.lag_cycles = 10;
  stuck.stuck_joint = 1;
  stuck.stuck_from = 5;
  const ExecutionResult caught = ExecuteTaskPlan(stuck, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(caught.stop, ExecutionStop::kTrackingError);
  EXPECT_NE(caught.message.find("joint j1"), std::string::npos) << caught.message;
  EXPECT_NE(caught.message.find("220 ms"), std::string::npos) << caught.message;
}

TEST(ExecutorTest, NoProductBetweenThePadsIsNoContact) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.width = 0;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kNoContact);
  EXPECT_EQ(r.last_phase, 2);
}

TEST(ExecutorTest, AProductLostWhileCarriedIsAGraspLost) {
  PlanFixture f;
  FakeBackend b(f.chain);
  const ExecutionResult full = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  int carry_cycle = 0;
  while (!(full.log[carry_cycle].action == "move" && full.log[carry_cycle].phase == 2)) ++carry_cycle;
  FakeBackend drop(f.chain);
  drop.drop_at = carry_cycle + 10;
  const ExecutionResult r = ExecuteTaskPlan(drop, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kGraspLost);
  EXPECT_NE(r.message.find("grasp lost"), std::string::npos);
}

// Guarded placing: the product meets its support halfway down the placing move (the pads' load
// drops from 0.8 N to 0): the gripper opens there, once, and the rest of the move and the retreat
// go on with the hand open.
TEST(ExecutorTest, ThePlacingMoveOpensWhereTheSupportTakesTheProduct) {
  PlanFixture f;
  FakeBackend b(f.chain);
  const ExecutionResult full = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  std::vector<int> placing;  // the cycles of the placing move
  for (size_t k = 0; k < full.log.size(); ++k)
    if (full.log[k].action == "move" && full.log[k].phase == 3) placing.push_back(static_cast<int>(k));
  ASSERT_GT(placing.size(), 10u);
  FakeBackend touch(f.chain);
  touch.touchdown_at = placing[placing.size() / 2];
  const ExecutionResult r = ExecuteTaskPlan(touch, f.chain, f.plan, f.timed, NoReactive());
  ASSERT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  EXPECT_GT(r.touchdown_s, 0);
  int releases = 0, moves = 0, forced_after = 0, first_release = -1;
  for (size_t k = 0; k < r.log.size(); ++k) {
    const ExecutionSample& s = r.log[k];
    if (s.action == "release") {
      ++releases;
      if (first_release < 0) first_release = static_cast<int>(k);
    }
    moves += s.action == "move";
    if (first_release >= 0 && s.action == "move") forced_after += s.grip_command_n > 0;
  }
  EXPECT_EQ(r.log[first_release].phase, 3);  // opened in the placing move, not after it
  EXPECT_NEAR(r.log[first_release].t_s, r.touchdown_s + testing::kControlPeriod_s, 1e-9);
  EXPECT_LE(r.touchdown_s - r.log[touch.touchdown_at].t_s, 4 * testing::kControlPeriod_s);  // within 80 ms
  EXPECT_EQ(releases, static_cast<int>(std::ceil(NoReactive().release_wait_s / testing::kControlPeriod_s)));
  EXPECT_EQ(moves, static_cast<int>(f.timed.samples.q.size()));  // every set point still streamed
  EXPECT_EQ(forced_after, 0);
  // The support pushing the product up turns the load against its direction: the same.
  FakeBackend pushed(f.chain);
  pushed.touchdown_at = touch.touchdown_at;
  pushed.load_at_touchdown = Eigen::Vector2d(0, -1.5);
  EXPECT_NEAR(ExecuteTaskPlan(pushed, f.chain, f.plan, f.timed, NoReactive()).touchdown_s, r.touchdown_s, 1e-9);
  // A sideways drag of the same size leaves the weight on the pads: no early release.
  FakeBackend dragged(f.chain);
  dragged.touchdown_at = touch.touchdown_at;
  dragged.load_at_touchdown = Eigen::Vector2d(0.8, 0.8);
  EXPECT_EQ(ExecuteTaskPlan(dragged, f.chain, f.plan, f.timed, NoReactive()).touchdown_s, -1);
}

TEST(ExecutorTest, ANonFiniteReadingIsABadReading) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.nan_torsion = true;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kBadReading);
  EXPECT_NE(r.message.find("not finite"), std::string::npos);
}

// The sensors are the backend's: a sensor frame the chain lacks, or too few sensors, is named.
TEST(ExecutorTest, ReactiveControlNamesASensorFrameTheChainLacks) {
  PlanFixture f;
  FakeBackend missing(f.chain);
  missing.mutable_info().proximity[2].frame = "nowhere";
  EXPECT_THROW(
      try { ExecuteTaskPlan(missing, f.chain, f.plan, f.timed, ExecutorConfig{}); } catch (const RestockError& e) {
        EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
        throw;
      },
      RestockError);
  FakeBackend three(f.chain);
  three.mutable_info().proximity.pop_back();
  EXPECT_THROW(ExecuteTaskPlan(three, f.chain, f.plan, f.timed, ExecutorConfig{}), RestockError);
  ExecutorConfig plain;
  plain.reactive = false;  // without the reactive layer no sensor is needed
  EXPECT_EQ(ExecuteTaskPlan(three, f.chain, f.plan, f.timed, plain).stop, ExecutionStop::kCompleted);
}

TEST(ExecutorTest, TheReactiveLayerBendsThePlanWithinTheLimitsAndReturns) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.obstacle_from = 20;
  b.obstacle_to = 40;
  ExecutorConfig c;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, c);
  ASSERT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  double max_dev = 0;
  for (size_t k = 0; k < r.log.size(); ++k) {
    const ExecutionSample& s = r.log[k];
    max_dev = std::max(max_dev, (s.q_command - s.q_planned).norm());
    if (k > 0) {
      const VecX step = (s.q_command - r.log[k - 1].q_command).cwiseAbs();
      for (int j = 0; j < 3; ++j) EXPECT_LE(step[j], c.speed_fraction * 2.0 * testing::kControlPeriod_s + 1e-12);
    }
    if (static_cast<int>(k) >= 20 && static_cast<int>(k) < 40) {
      EXPECT_TRUE(s.trigger[1]);
    }
  }
  EXPECT_GT(max_dev, 1e-3);                                    // the plan was bent
  EXPECT_LT((r.log.back().q_command - r.log.back().q_planned).norm(), 1e-4);  // and rejoined
}

// A finger pushed open by the product reads past the gripper's range: the close starts from the
// range's end, so no command is refused and the grasp goes on.
// Closing in on the product (the grasp approach, the squeeze), the sensors see it by design: the
// triggers still switch, but the arm goes where the plan puts it, so the pads close on the
// planned grasp (pushed off, K's pads closed 17 mm off its axis and the squeeze pushed it out).
TEST(ExecutorTest, TheReactiveLayerStandsAsideWhileTheHandClosesInOnTheProduct) {
  PlanFixture f;
  FakeBackend plain(f.chain);
  const ExecutionResult full = ExecuteTaskPlan(plain, f.chain, f.plan, f.timed, NoReactive());
  int first = -1, last = -1;  // the grasp phase's cycles through the squeeze
  for (size_t k = 0; k < full.log.size(); ++k) {
    const ExecutionSample& s = full.log[k];
    if (s.phase == 1 && first < 0) first = static_cast<int>(k);
    if (s.phase == 1 || s.action == "close" || s.action == "settle") last = static_cast<int>(k);
  }
  ASSERT_GT(first, 0);
  FakeBackend b(f.chain);
  b.obstacle_from = first;
  b.obstacle_to = last + 1;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, ExecutorConfig{});
  ASSERT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  int triggered = 0;
  for (int k = first + 1; k <= last; ++k) {
    const ExecutionSample& s = r.log[k];
    triggered += s.trigger[1];
    EXPECT_LT(s.delta_q.norm(), 1e-12) << "cycle " << k << ", " << s.action;
    EXPECT_LT((s.q_command - s.q_planned).norm(), 1e-12) << "cycle " << k;
  }
  EXPECT_GT(triggered, 0);  // the sensor saw it all along
}

TEST(ExecutorTest, AFingerPushedOpenPastTheRangeDoesNotStopTheGrasp) {
  PlanFixture f;
  FakeBackend b(f.chain);
  b.pushed_open_m = 0.008;
  const ExecutionResult r = ExecuteTaskPlan(b, f.chain, f.plan, f.timed, NoReactive());
  EXPECT_EQ(r.stop, ExecutionStop::kCompleted) << r.message;
  for (const GripperCommand& c : b.gripper_log) {
    if (c.mode == GripperCommand::Mode::kOpening) {
      EXPECT_LE(c.opening_m, b.Info().gripper_max_opening_m);
    }
  }
}

}  // namespace
}  // namespace restock
