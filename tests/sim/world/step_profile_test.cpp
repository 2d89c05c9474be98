#include "sim/world/step_profile.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {


// Ten cycles of the default world at rest: MuJoCo counts every one of the 200 steps, its stages
// nest (each part within its whole), and the products standing on the tray and the shelf are in
// contact.
TEST(StepProfileTest, TimesEveryStepInNestedStages) {
  MujocoBackend backend(testing::BuildWorld(testing::DefaultScenePath()), nullptr);
  StepProfile p;
  {
    StepProfiler profiler(backend.mutable_world());
    EXPECT_THROW(StepProfiler second(backend.mutable_world()), std::logic_error) << "one clock at a time";
    for (int k = 0; k < 10; ++k) {
      ASSERT_TRUE(backend.WaitForNextCycle().ok());
      profiler.Sample();
    }
    p = profiler.Read();
  }
  const int steps_per_cycle = static_cast<int>(std::lround(0.02 / backend.world().model()->opt.timestep));
  EXPECT_EQ(p.steps, 10 * steps_per_cycle);
  std::map<std::string, double> us;
  for (const StepStage& s : p.stages) {
    EXPECT_GE(s.us_per_step, 0.0) << s.name;
    us[s.name] = s.us_per_step;
  }
  ASSERT_TRUE(us.count("step") && us.count("forward") && us.count("position") && us.count("pos_collision"));
  EXPECT_GT(us["step"], 0.0);
  EXPECT_LE(us["forward"], us["step"]);
  EXPECT_LE(us["position"] + us["velocity"] + us["actuation"] + us["acceleration"] + us["constraint"],
            us["forward"] * 1.001);
  EXPECT_LE(us["pos_kinematics"] + us["pos_inertia"] + us["pos_collision"] + us["pos_make"] + us["pos_project"],
            us["position"] * 1.001);
  EXPECT_GT(p.contacts, 0.0) << "the products stand on their supports";
  EXPECT_GE(p.constraint_rows, p.contacts);
  // The clock is removed with the profiler: another may be made.
  EXPECT_NO_THROW(StepProfiler again(backend.mutable_world()));
}

}  // namespace
}  // namespace restock
