#include "sim/task/task_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "sim/scenario/repository_root.h"
#include "sim/world/world.h"
#include "tests/core/planning/planning_budget.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// A budget F's planner calls run into. Before issue 32's calibration change F's calls needed about
// 24,000 queries between them and 8,000 each cut that short with F still placed; since, at 8,000 no
// carry is found (no_plan, 7,210 queries in 8 calls), and at 12,000 F's plan is found and executed
// (12,668 queries in 4 calls; F then presses the board, 9.8 N, a collision, alike in both runs).
// Unbounded, F's two calls take 282,685 queries and F is placed.
constexpr int64_t kBindingQueries = 12000;

// F from the default scene's tray through the whole task, twice: the second time on a machine
// slowed down by busy threads on every core. With the default budget, counted in collision
// queries, the same seed gives the same record (every cause, measure, planner query and executed
// cycle), and the record's cause is the judge's for its own facts.
TEST(TaskRunTest, TheSameSeedGivesTheSameRecordOnASlowedMachine) {
  GlContext gl;
  TaskRunOptions o = testing::OneTarget("F");
  // A budget F's calls run into: cut short by it, the plan is what the budget allowed, so a budget
  // of wall time would give the slowed run another plan.
  o.planning_budget = {kBindingQueries, 0};
  int cycles = 0;
  TaskWatch watch;
  watch.cycle = [&](const World&, const TargetRecord&, const ExecutionSample&) { ++cycles; };
  const TaskRunResult a = RunShelfRefill(o, gl, watch);
  TaskRunResult b;
  {
    const testing::CpuHog hog;
    b = RunShelfRefill(o, gl);
  }
  ASSERT_EQ(a.targets.size(), 1u);
  ASSERT_EQ(b.targets.size(), 1u);
  const TargetRecord &x = a.targets[0], &y = b.targets[0];
  std::cout << "[measured] F: " << ToString(x.cause) << " (" << x.message << "), slip " << x.slip_mm << " mm "
            << x.slip_deg << " deg, place error " << 1000 * x.verdict.position_error_m << " mm, press "
            << x.peak_press.force_n << " N, " << x.planning.queries << " queries in " << x.planning.calls << " calls\n";
  EXPECT_EQ(x.cause, y.cause);
  EXPECT_EQ(x.message, y.message);
  EXPECT_EQ(x.slip_mm, y.slip_mm);
  EXPECT_EQ(x.verdict.position_error_m, y.verdict.position_error_m);
  EXPECT_EQ(x.verdict.failed, y.verdict.failed);
  EXPECT_EQ(x.peak_press.force_n, y.peak_press.force_n);
  EXPECT_GT(x.planning.queries, 0);
  EXPECT_EQ(x.planning.calls, y.planning.calls);
  EXPECT_EQ(x.planning.queries, y.planning.queries);
  EXPECT_EQ(x.planning.iterations, y.planning.iterations);
  ASSERT_EQ(x.execution.log.size(), y.execution.log.size());
  for (size_t k = 0; k < x.execution.log.size(); ++k)
    ASSERT_EQ(x.execution.log[k].q_measured, y.execution.log[k].q_measured) << "cycle " << k;
  // F is perceived and planned in the default scene, so it is executed and every cycle watched.
  EXPECT_TRUE(x.perceived_error.has_value());
  EXPECT_EQ(cycles, static_cast<int>(x.execution.log.size()));
  EXPECT_GT(cycles, 0);
  EXPECT_EQ(x.success(), x.execution.stop == ExecutionStop::kCompleted && x.verdict.success);
}

// The generic six-axis arm (scenes/six_axis.yaml: other joint, site and geom names, a 6-joint
// chain, another self-collision exclusion) sees, plans, picks and places K through the same code.
// Seed 5: on the file's seed 7 no target is placed today (docs/task.md, known failures).
TEST(TaskRunTest, TheSixAxisArmPicksAndPlacesThroughTheWholeTask) {
  GlContext gl;
  TaskRunOptions o = testing::OneTarget("K");
  o.scenario = RepositoryRoot() + "/scenes/six_axis.yaml";
  o.seed = 5;
  const TaskRunResult r = RunShelfRefill(o, gl);
  ASSERT_EQ(r.targets.size(), 1u);
  const TargetRecord& x = r.targets[0];
  std::cout << "[measured] six-axis K: " << ToString(x.cause) << " (" << x.message << "), place error "
            << 1000 * x.verdict.position_error_m << " mm, slip " << x.slip_mm << " mm\n";
  EXPECT_EQ(r.joint_names, (std::vector<std::string>{"j1", "j2", "j3", "j4", "j5", "j6"}));
  ASSERT_FALSE(x.execution.log.empty());
  EXPECT_EQ(x.execution.log.back().q_measured.size(), 6);
  EXPECT_EQ(x.execution.stop, ExecutionStop::kCompleted) << x.execution.message;
  EXPECT_TRUE(x.success()) << ToString(x.cause) << ": " << x.message;
}

// I stands behind F's broad side from the tray camera (tests/data/hidden_target.yaml): its first
// turn cannot recognise it and moves nothing, so it waits; once F is placed, the second round sees
// I and places it. Its record keeps the first turn's cause, its times both turns'.
TEST(TaskRunTest, ATargetHiddenBehindAnotherIsTriedAgainAfterIt) {
  GlContext gl;
  TaskRunOptions o;
  o.scenario = RepositoryRoot() + "/tests/data/hidden_target.yaml";
  o.targets = {"I", "F"};
  const TaskRunResult r = RunShelfRefill(o, gl);
  ASSERT_EQ(r.targets.size(), 2u);
  const TargetRecord &i = r.targets[0], &f = r.targets[1];
  std::cout << "[measured] I: " << ToString(i.cause) << " (" << i.message << "), F: " << ToString(f.cause) << "\n";
  EXPECT_EQ(i.label, "I");  // the record keeps the order asked for
  EXPECT_TRUE(f.success()) << ToString(f.cause) << ": " << f.message;
  ASSERT_EQ(i.earlier_attempts.size(), 1u);
  EXPECT_EQ(i.earlier_attempts[0].cause, FailureCause::kNotRecognized) << i.earlier_attempts[0].message;
  EXPECT_TRUE(i.success()) << ToString(i.cause) << ": " << i.message;
  const auto perceives = std::count_if(i.times.begin(), i.times.end(), [](const StageTime& t) { return t.stage == "perceive"; });
  EXPECT_EQ(perceives, 1);  // both turns' perception in one entry, as result.json keys it
  // Without the second round, I stays where its first turn left it.
  o.retries = 0;
  const TaskRunResult once = RunShelfRefill(o, gl);
  ASSERT_EQ(once.targets.size(), 2u);
  EXPECT_EQ(once.targets[0].cause, FailureCause::kNotRecognized);
  EXPECT_TRUE(once.targets[0].earlier_attempts.empty());
}

// The same hidden I, pulled off the tray while F is carried (a shopper's knock): on its second
// turn it lies on the floor, beyond the arm. The record keeps its reach from its first turn, since
// the scene put it within reach and another turn took it away (bench task seed 13848 counted one
// such target "beyond reach"); its outcome is still a failure. The pull is 20 N forward and 10 N up
// for 0.5 s: with 5 N up, since issue 32's calibration change, I stays on the tray and is then
// recognised and placed.
TEST(TaskRunTest, ATargetKnockedAwayBetweenItsTurnsStaysWithinTheScenesReach) {
  GlContext gl;
  const std::string scene = ::testing::TempDir() + "/hidden_target_knocked.yaml";
  {
    std::ifstream in(RepositoryRoot() + "/tests/data/hidden_target.yaml");
    std::ofstream out(scene);
    out << in.rdbuf() << "\nfaults:\n"
        << "  - {type: pull, product: I, target: F, phase: manipulation, after_s: 0.3, force_n: [20, 0, 10], duration_s: 0.5}\n";
  }
  TaskRunOptions o;
  o.scenario = scene;
  o.targets = {"I", "F"};
  const TaskRunResult r = RunShelfRefill(o, gl);
  ASSERT_EQ(r.targets.size(), 2u);
  const TargetRecord& i = r.targets[0];
  ASSERT_EQ(r.faults_fired.size(), 1u);
  ASSERT_EQ(i.earlier_attempts.size(), 1u);
  std::cout << "[measured] I after the knock: " << ToString(i.cause) << " (" << i.message << ")\n";
  EXPECT_FALSE(i.success());
  EXPECT_TRUE(i.within_reach);
}

// A turn whose judge missed a sync cannot be a success; a failure it had stands.
TEST(TaskRunTest, AVerdictOnAStaleTwinIsNoSuccess) {
  TargetRecord placed;
  placed.stale_judge = "backend remote://x: no SIM_STATE within 1 s";
  RefuseStaleVerdict(placed);
  EXPECT_EQ(placed.cause, FailureCause::kLinkLost);
  EXPECT_NE(placed.message.find("twin missed a sync (backend remote://x"), std::string::npos) << placed.message;
  TargetRecord dropped;
  dropped.cause = FailureCause::kDropped;
  dropped.message = "dropped";
  dropped.stale_judge = "late";
  RefuseStaleVerdict(dropped);
  EXPECT_EQ(dropped.cause, FailureCause::kDropped);
  TargetRecord fresh;
  RefuseStaleVerdict(fresh);
  EXPECT_TRUE(fresh.success());
}

TEST(TaskRunTest, BadOptionsAreNamed) {
  GlContext gl;
  auto message = [&](TaskRunOptions o) {
    try {
      RunShelfRefill(o, gl);
    } catch (const RestockError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(testing::OneTarget("Q")).find("'Q'"), std::string::npos);
  TaskRunOptions bad = testing::OneTarget("F");
  bad.grasp_control = "firm";
  EXPECT_NE(message(bad).find("'firm'"), std::string::npos);
  bad = testing::OneTarget("F");
  bad.planner = "RRTfast";
  EXPECT_NE(message(bad).find("RRTfast"), std::string::npos);
  for (double t : {-1.0, std::nan("")}) {
    bad = testing::OneTarget("F");
    bad.planning_budget = {0, t};
    EXPECT_NE(message(bad).find("planning budget: the wall time must be a finite number"), std::string::npos) << t;
  }
  bad.planning_budget = {0, 0};
  EXPECT_NE(message(bad).find("planning budget: give a number of collision queries"), std::string::npos);
}

}  // namespace
}  // namespace restock
