#include "sim/trials/reactive_trials.h"

#include <gtest/gtest.h>

#include <iostream>

#include "sim/scenario/repository_root.h"
#include "sim/world/world.h"

namespace restock {
namespace {

constexpr uint64_t kStockGapSeed = 5;  // a 12 mm gap to the unmapped stock, entering 9 deg towards it
constexpr double kMoreClearance_m = 0.003;  // the layer keeps the gripper at least this much farther off

// Figures 22-23: placing beside stock the map does not contain, the planned path brushes it: the
// finger touches the stock without the proximity layer and keeps clear with it; the sensor on that
// side triggers during the place and the arm leaves its plan there.
TEST(ReactiveTrialsTest, TheProximityLayerKeepsTheGripperOffStockTheMapMisses) {
  ReactiveTrialOptions o;
  o.scenario = RepositoryRoot() + "/scenes/bench_reactive.yaml";
  o.seed = kStockGapSeed;
  auto plan = PlanReactiveTrial(o);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const ReactiveTrialResult off = RunReactiveTrial(plan.value(), false);
  const ReactiveTrialResult on = RunReactiveTrial(plan.value(), true);
  for (const auto* r : {&off, &on})
    std::cout << "[measured] reactive " << (r == &on) << ": " << ToString(r->execution.stop) << ", collided "
              << r->collided << " (" << r->first_contact << ", peak " << r->peak_contact_n << " N), min distance "
              << 1000 * r->min_distance_m.value_or(std::nan("")) << " mm, placement error " << r->placement_error_m * 1000 << " mm\n";
  EXPECT_TRUE(off.collided);
  ASSERT_TRUE(off.min_distance_m && on.min_distance_m) << "both runs reach the release";
  EXPECT_LT(*off.min_distance_m, 0);
  ASSERT_EQ(on.execution.stop, ExecutionStop::kCompleted) << on.execution.message;
  EXPECT_FALSE(on.collided) << on.first_contact;
  EXPECT_GT(*on.min_distance_m, *off.min_distance_m + kMoreClearance_m);
  int triggered = 0;
  double max_dq = 0;
  for (const ExecutionSample& s : on.execution.log) {
    if (s.phase != 3) continue;
    triggered += s.trigger[0] || s.trigger[1];
    max_dq = std::max(max_dq, s.delta_q.norm());
  }
  EXPECT_GT(triggered, 0);
  EXPECT_GT(max_dq, 0.01);  // rad: the plan was bent, not merely watched
  // Pushed away from the stock, the product stands off its target: the price of not touching.
  EXPECT_GT(on.placement_error_m, off.placement_error_m);
}

}  // namespace
}  // namespace restock
