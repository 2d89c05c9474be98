#include "sim/task/task_run.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sensors/gl_context.h"
#include "sim/cell/robot_server.h"
#include "sim/task/scene_draw.h"
#include "sim/world/world.h"
#include "tests/sim/test_worlds.h"

// The task over a remote link: in link_tests, which ctest runs alone (RUN_SERIAL), because the
// served cell and the client keep wall-clock time on the same machine.

namespace restock {
namespace {

// The whole task over the links of a served cell on loopback: the same code perceives,
// plans and executes through RemoteBackend, and the judge reads a twin synced from SIM_STATE.
// Perception and planning see what they see in-process, so they agree to float32 rounding (the
// Simple Message wire type); execution runs paced to wall time, where the grasp's contacts amplify
// that rounding, so its outcome is printed here and compared over 20 seeds by `restock bench link`.
TEST(TaskRunTest, TheWholeTaskRunsOverTheLink) {
  constexpr double kFloat32Rad = 1e-6;  // float32's resolution near 3 rad is 2.4e-7 rad; planning amplifies it a little
  const TaskRunOptions local = testing::OneTarget("F");
  ServedCell served(LoadReachableScenario(local.scenario, std::nullopt, DefaultWorldPaths()), /*with_gl=*/true);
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
