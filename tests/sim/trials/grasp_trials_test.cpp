#include "sim/trials/grasp_trials.h"

#include <gtest/gtest.h>

#include <iostream>

#include "sim/scenario/repository_root.h"
#include "sim/world/world.h"

namespace restock {
namespace {

constexpr double kMaxForceN = 40;       // the gripper's
constexpr double kSlipDegLimit = 2.0;   // the aim for slipping control (docs/control.md)
// A held product creeps along the pads while the arm turns whatever the grip (constant_max shows
// it; docs/control.md); slipping control may add at most this much to that floor.
constexpr double kSlipOverFloorMm = 1.0;
constexpr uint64_t kReachableSeed = 5;           // product E lies within reach for this placement
// Grip at rest on the tray / the lift's largest static part. Measured 7.2 / 16.4 N since the plan's
// timing stays on its checked path (140c77a); the lift that bulged off it loaded the grasp more
// (the share held at 0.25 then).
constexpr double kRestingShare = 0.5;

GraspTrialPlan PlanE(int pulses) {
  GraspTrialOptions o;
  o.scenario = RepositoryRoot() + "/scenes/bench_grasp.yaml";
  o.product = "E";
  o.seed = kReachableSeed;
  o.pulses = pulses;
  auto plan = PlanGraspTrial(o);
  EXPECT_TRUE(plan.ok()) << plan.error().message;
  return plan.value();
}

GraspTrialResult RunController(const GraspTrialPlan& plan, const std::string& controller) {
  return RunGraspTrial(plan, NamedGraspController(controller, plan.product_mass_kg, plan.product_mu, kMaxForceN).value());
}

void Print(const std::string& what, const GraspTrialResult& r) {
  std::cout << "[measured] " << what << ": " << ToString(r.execution.stop) << ", dropped " << r.dropped << ", slip "
            << r.slip_mm << " mm " << r.slip_deg << " deg, grip mean " << r.grip_mean_n << " N peak " << r.grip_peak_n
            << " N, static minimum " << r.static_min_n << " N\n";
}

// Slipping control completed the trial holding the product: turned within the bound, slid no
// farther than the maximum force's run of the same trial (the simulator's floor) plus a margin.
void ExpectHeldAsTheMaximumHolds(const GraspTrialResult& slipping, const GraspTrialResult& floor) {
  ASSERT_EQ(slipping.execution.stop, ExecutionStop::kCompleted) << slipping.execution.message;
  EXPECT_FALSE(slipping.dropped);
  EXPECT_LE(slipping.slip_deg, kSlipDegLimit);
  EXPECT_LE(slipping.slip_mm, floor.slip_mm + kSlipOverFloorMm);
}

// Figure 21: lifted from rest with the plan's accelerations, the grasp force rises with the load
// and peaks through the dynamic part; the product stays put.
TEST(GraspTrialsTest, LiftingTheGraspForceRisesWithTheLoadAndThePeakComesFromTheDynamicPart) {
  const GraspTrialPlan plan = PlanE(0);
  const GraspTrialResult slipping = RunController(plan, "slipping");
  const GraspTrialResult floor = RunController(plan, "constant_max");
  Print("lift, slipping", slipping);
  Print("lift, constant_max", floor);
  ASSERT_NO_FATAL_FAILURE(ExpectHeldAsTheMaximumHolds(slipping, floor));
  // Before the lift, the product resting on the tray, the grip is a small part of what the lift
  // needs; during it the static part follows the load up and the dynamic part adds a peak on top.
  double settle_grip = 0, lift_static_max = 0, lift_dynamic_max = 0;
  for (const ExecutionSample& s : slipping.execution.log) {
    if (s.action == "settle") settle_grip = s.grip_command_n;
    if (s.action == "move" && s.phase == 2) {
      lift_static_max = std::max(lift_static_max, s.static_n);
      lift_dynamic_max = std::max(lift_dynamic_max, s.dynamic_n);
    }
  }
  EXPECT_LT(settle_grip, kRestingShare * lift_static_max);
  EXPECT_GT(lift_static_max, slipping.static_min_n);
  EXPECT_GT(lift_dynamic_max, 0.5);
}

// Figure 20: force and torque pulses on the held product. Slipping control raises the grip in time;
// the translational minimum force, weight / (2 mu), on the same trial lets it go.
TEST(GraspTrialsTest, UnderPulsesSlippingControlHoldsWhereTheMinimumForceDrops) {
  const GraspTrialPlan plan = PlanE(3);
  const GraspTrialResult slipping = RunController(plan, "slipping");
  const GraspTrialResult minimum = RunController(plan, "constant_min");
  const GraspTrialResult floor = RunController(plan, "constant_max");
  Print("pulses, slipping", slipping);
  Print("pulses, constant_min", minimum);
  Print("pulses, constant_max", floor);
  ASSERT_NO_FATAL_FAILURE(ExpectHeldAsTheMaximumHolds(slipping, floor));
  EXPECT_TRUE(minimum.dropped || minimum.slip_mm > 2 || minimum.slip_deg > 2);
  // The pulses are the same for all: the hold ran as long for slipping and constant_max.
  EXPECT_EQ(slipping.execution.log.size(), floor.execution.log.size());
}

TEST(GraspTrialsTest, UnknownControllersAndProductsAreNamed) {
  auto bad = NamedGraspController("firm", 0.2, 0.6, kMaxForceN);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'firm'"), std::string::npos);
  GraspTrialOptions o;
  o.scenario = RepositoryRoot() + "/scenes/bench_grasp.yaml";
  o.product = "Z";
  try {
    (void)PlanGraspTrial(o);
    FAIL() << "an unknown product must throw";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("'Z'"), std::string::npos);
  }
}

}  // namespace
}  // namespace restock
