#include "sim/trials/reactive_trials.h"

#include <gtest/gtest.h>

#include <iostream>

#include "sim/scenario/repository_root.h"
#include "sim/world/world.h"

namespace restock {
namespace {

constexpr uint64_t kStockGapSeed = 5;  // a 12 mm gap to the unmapped stock, entering 9 deg towards it
constexpr uint64_t kLateSightingSeed = 209;  // prox1 first meets the stock 4 mm off, 9 deg entry
constexpr uint64_t kBlindSeed = 229;   // a pad touches the stock 0.12 s before any ray meets it
constexpr double kMoreClearance_m = 0.003;  // the layer keeps the gripper at least this much farther off

// The benchmark's trial for `seed`, planned.
Expected<ReactiveTrialPlan> PlannedTrial(uint64_t seed) {
  ReactiveTrialOptions o;
  o.scenario = RepositoryRoot() + "/scenes/bench_reactive.yaml";
  o.seed = seed;
  return PlanReactiveTrial(o);
}

// Figures 22-23: placing beside stock the map does not contain, the planned path brushes it: the
// finger touches the stock without the proximity layer and keeps clear with it; the sensor on that
// side triggers during the place and the arm leaves its plan there.
TEST(ReactiveTrialsTest, TheProximityLayerKeepsTheGripperOffStockTheMapMisses) {
  const Expected<ReactiveTrialPlan> plan = PlannedTrial(kStockGapSeed);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const ReactiveTrialResult off = RunReactiveTrial(plan.value(), false);
  const ReactiveTrialResult on = RunReactiveTrial(plan.value(), true);
  for (const auto* r : {&off, &on})
    std::cout << "[measured] reactive " << (r == &on) << ": " << ToString(r->execution.stop) << ", collided "
              << r->collided << " (" << r->first_contact << ", peak " << r->peak_contact_n << " N), min distance "
              << 1000 * r->min_distance_m.value_or(std::nan("")) << " mm, placement error " << r->placement_error_m * 1000 << " mm\n";
  EXPECT_TRUE(off.collided);
  EXPECT_TRUE(StockSeenBeforeTouched(off)) << "a trial the layer can be judged on";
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

// Seen only 4 mm off, the stock asks eq. 5 for a push of about 9 cm at once. Unbounded, it threw
// the hand 8 cm sideways in 0.1 s, the product turned in the grasp and struck the stock (7 N);
// at the push's speed limit the hand clears it.
TEST(ReactiveTrialsTest, ALateSightingStillClearsTheStock) {
  const Expected<ReactiveTrialPlan> plan = PlannedTrial(kLateSightingSeed);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const ReactiveTrialResult on = RunReactiveTrial(plan.value(), true);
  std::cout << "[measured] seen at " << on.stock_seen_s.value_or(-1) << " s, peak contact " << on.peak_contact_n
            << " N (" << on.first_contact << "), placement error " << 1000 * on.placement_error_m << " mm\n";
  ASSERT_EQ(on.execution.stop, ExecutionStop::kCompleted) << on.execution.message;
  ASSERT_TRUE(on.stock_seen_s);
  EXPECT_FALSE(on.collided) << on.first_contact << " at " << on.first_contact_s.value_or(-1) << " s";
}

// A pad that meets the stock before the palm's sideways rays pass its front: the layer never had
// a chance, and the trial is a blind draw the benchmark replaces.
TEST(ReactiveTrialsTest, ATouchBeforeAnySightingIsABlindDraw) {
  const Expected<ReactiveTrialPlan> plan = PlannedTrial(kBlindSeed);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const ReactiveTrialResult off = RunReactiveTrial(plan.value(), false);
  ASSERT_TRUE(off.collided && off.first_contact_s);
  EXPECT_TRUE(!off.stock_seen_s || *off.stock_seen_s > *off.first_contact_s) << *off.stock_seen_s;
  EXPECT_FALSE(StockSeenBeforeTouched(off));
}

}  // namespace
}  // namespace restock
