#include "sim/task_run.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world.h"
#include "tests/sim/served_world.h"

namespace restock {
namespace {

TaskRunOptions OneTarget(const std::string& label) {
  TaskRunOptions o;
  o.scenario = RepositoryRoot() + "/scenes/default.yaml";
  o.targets = {label};
  return o;
}

// F from the default scene's tray through the whole task, twice: the same seed gives the same
// record (every cause, measure and executed cycle), and the record's cause is the judge's for its
// own facts.
// Each planner call gets 60 s, not 5: the calls take about 0.2 s here but 20 times as long under
// ASan, where a call cut short by its budget made the two runs differ (docs/reliability.md).
TEST(TaskRunTest, TheSameSeedGivesTheSameRecord) {
  GlContext gl;
  TaskRunOptions o = OneTarget("F");
  o.planning_time_s = 60;
  int cycles = 0;
  TaskWatch watch;
  watch.cycle = [&](const World&, const TargetRecord&, const ExecutionSample&) { ++cycles; };
  const TaskRunResult a = RunShelfRefill(o, gl, watch);
  const TaskRunResult b = RunShelfRefill(o, gl);
  ASSERT_EQ(a.targets.size(), 1u);
  ASSERT_EQ(b.targets.size(), 1u);
  const TargetRecord &x = a.targets[0], &y = b.targets[0];
  std::cout << "[measured] F: " << ToString(x.cause) << " (" << x.message << "), slip " << x.slip_mm << " mm "
            << x.slip_deg << " deg, place error " << 1000 * x.verdict.position_error_m << " mm, press "
            << x.peak_press.force_n << " N\n";
  EXPECT_EQ(x.cause, y.cause);
  EXPECT_EQ(x.message, y.message);
  EXPECT_EQ(x.slip_mm, y.slip_mm);
  EXPECT_EQ(x.verdict.position_error_m, y.verdict.position_error_m);
  EXPECT_EQ(x.verdict.failed, y.verdict.failed);
  EXPECT_EQ(x.peak_press.force_n, y.peak_press.force_n);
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
// chain, another self-collision exclusion) sees, plans, picks and places F through the same code.
TEST(TaskRunTest, TheSixAxisArmPicksAndPlacesThroughTheWholeTask) {
  GlContext gl;
  TaskRunOptions o = OneTarget("F");
  o.scenario = RepositoryRoot() + "/scenes/six_axis.yaml";
  const TaskRunResult r = RunShelfRefill(o, gl);
  ASSERT_EQ(r.targets.size(), 1u);
  const TargetRecord& x = r.targets[0];
  std::cout << "[measured] six-axis F: " << ToString(x.cause) << " (" << x.message << "), place error "
            << 1000 * x.verdict.position_error_m << " mm, slip " << x.slip_mm << " mm\n";
  EXPECT_EQ(r.joint_names, (std::vector<std::string>{"j1", "j2", "j3", "j4", "j5", "j6"}));
  ASSERT_FALSE(x.execution.log.empty());
  EXPECT_EQ(x.execution.log.back().q_measured.size(), 6);
  EXPECT_EQ(x.execution.stop, ExecutionStop::kCompleted) << x.execution.message;
  EXPECT_TRUE(x.success()) << ToString(x.cause) << ": " << x.message;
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
  EXPECT_NE(message(OneTarget("Q")).find("'Q'"), std::string::npos);
  TaskRunOptions bad = OneTarget("F");
  bad.grasp_control = "firm";
  EXPECT_NE(message(bad).find("'firm'"), std::string::npos);
  bad = OneTarget("F");
  bad.planner = "RRTfast";
  EXPECT_NE(message(bad).find("RRTfast"), std::string::npos);
  for (double t : {0.0, -1.0, std::nan("")}) {
    bad = OneTarget("F");
    bad.planning_time_s = t;
    EXPECT_NE(message(bad).find("planning time must be positive and finite"), std::string::npos) << t;
  }
}

}  // namespace
}  // namespace restock

namespace restock {
namespace {

// The whole task over the links of a served cell on loopback (issue 15): the same code perceives,
// plans and executes through RemoteBackend, and the judge reads a twin synced from SIM_STATE.
// Perception and planning see what they see in-process, so they agree to float32 rounding (the
// Simple Message wire type); execution runs paced to wall time, where the grasp's contacts amplify
// that rounding, so its outcome is printed here and compared over 20 seeds by `restock bench link`.
TEST(TaskRunTest, TheWholeTaskRunsOverTheLink) {
  constexpr double kFloat32Rad = 1e-6;  // float32's resolution near 3 rad is 2.4e-7 rad; planning amplifies it a little
  const TaskRunOptions local = OneTarget("F");
  testing::ServedWorld served(local.scenario, std::nullopt, /*with_gl=*/true);
  ASSERT_GT(served.port(), 0);
  GlContext gl;  // the client's: its camera calibration and the twin's pictures
  TaskRunOptions o = local;
  o.backend = served.url();
  const TaskRunResult remote = RunShelfRefill(o, gl);
  const TaskRunResult inproc = RunShelfRefill(local, gl);
  ASSERT_EQ(remote.targets.size(), 1u);
  ASSERT_EQ(inproc.targets.size(), 1u);
  const TargetRecord &x = remote.targets[0], &y = inproc.targets[0];
  std::cout << "[measured] F over the link: " << ToString(x.cause) << ", " << 1000 * x.verdict.position_error_m
            << " mm from the target; in-process: " << ToString(y.cause) << ", " << 1000 * y.verdict.position_error_m << " mm\n";
  for (const std::string& e : remote.link_events) std::cout << "  link " << e << "\n";
  EXPECT_EQ(remote.backend, o.backend);
  // The same frame (lossless over the link, the same noise draw, the same instant) gives the same pose.
  ASSERT_TRUE(x.perceived_error.has_value() && y.perceived_error.has_value());
  // The twin's poses are one physics substep newer than the live world's (MuJoCo's poses lag the
  // step's integration), and resting products move far less than a micrometre in a substep.
  constexpr double kRestingMoveM = 1e-6, kRestingTurnDeg = 1e-4;
  std::cout << "  perceived error over the link minus in-process: " << x.perceived_error->trans_m - y.perceived_error->trans_m
            << " m, " << x.perceived_error->rot_deg - y.perceived_error->rot_deg << " deg\n";
  EXPECT_NEAR(x.perceived_error->trans_m, y.perceived_error->trans_m, kRestingMoveM);
  EXPECT_NEAR(x.perceived_error->rot_deg, y.perceived_error->rot_deg, kRestingTurnDeg);
  EXPECT_EQ(x.place_point_B, y.place_point_B);
  // The same plan, to the wire's rounding, up to the grasp.
  ASSERT_GT(x.execution.log.size(), 100u);
  ASSERT_GT(y.execution.log.size(), 100u);
  for (size_t k = 0; k < std::min(x.execution.log.size(), y.execution.log.size()) && x.execution.log[k].phase < 2; ++k)
    ASSERT_LT((x.execution.log[k].q_planned - y.execution.log[k].q_planned).cwiseAbs().maxCoeff(), kFloat32Rad) << "cycle " << k;
  // Executed over the link to the end, judged from the twin, and the controller took every point.
  EXPECT_NE(x.execution.stop, ExecutionStop::kLinkLost);
  EXPECT_GT(x.verdict.position_error_m, 0);
  for (const std::string& e : remote.link_events) EXPECT_EQ(e.find("refused"), std::string::npos) << e;
}

}  // namespace
}  // namespace restock
