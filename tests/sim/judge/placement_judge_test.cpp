#include "sim/judge/placement_judge.h"

#include <gtest/gtest.h>

namespace restock {
namespace {

constexpr double kBoardTop = 0.30;

// E standing on the board 5 mm from its target, 1 mm proud of the board (its box settles into
// MuJoCo's soft contact by less than that), nothing else moved, no press.
PlacementFacts GoodPlacement() {
  PlacementFacts f;
  f.target_B = Vec3(0.80, 0.10, kBoardTop);
  f.X_BO = PoseFromXyzYaw(Vec3(0.803, 0.104, kBoardTop + 0.001), 0.4);
  f.board_top_z = kBoardTop;
  f.others = {{"A_0", 0.002}, {"D_0", 0.0}};
  f.peak_press_n = 0.2;
  return f;
}

TEST(PlacementJudgeTest, AGoodPlacementSucceedsWithItsMeasures) {
  const PlacementVerdict v = JudgePlacement(GoodPlacement());
  EXPECT_TRUE(v.success) << v.failed;
  EXPECT_NEAR(v.position_error_m, 0.005, 1e-12);
  EXPECT_NEAR(v.height_above_board_m, 0.001, 1e-12);
  EXPECT_NEAR(v.tilt_deg, 0.0, 1e-6);
  EXPECT_NEAR(v.max_other_moved_m, 0.002, 1e-12);
  EXPECT_EQ(v.most_moved, "A_0");
}

// Each criterion just past its bound fails by name; just inside it passes.
TEST(PlacementJudgeTest, EachCriterionFailsByNameJustPastItsBound) {
  const PlacementCriteria c;
  auto judged = [&](auto edit) {
    PlacementFacts f = GoodPlacement();
    edit(f);
    return JudgePlacement(f, c);
  };
  auto tilted = [](double deg) {
    return [deg](PlacementFacts& f) {
      f.X_BO.linear() = Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitX()).toRotationMatrix();
    };
  };
  EXPECT_EQ(judged(tilted(c.upright_deg + 0.1)).failed, "upright");
  EXPECT_TRUE(judged(tilted(c.upright_deg - 0.1)).success);
  EXPECT_NEAR(judged(tilted(7)).tilt_deg, 7, 1e-9);
  auto shifted = [](double d) { return [d](PlacementFacts& f) { f.X_BO.translation().head<2>() = f.target_B.head<2>() + Vec3(0.6, 0.8, 0).head<2>() * d; }; };
  EXPECT_EQ(judged(shifted(0.0201)).failed, "position");
  EXPECT_TRUE(judged(shifted(0.0199)).success);
  // Lying on the board beside its target, or held 1 cm above it, it does not rest on the board.
  EXPECT_EQ(judged([](PlacementFacts& f) { f.X_BO.translation().z() = kBoardTop + 0.011; }).failed, "rest");
  EXPECT_EQ(judged([](PlacementFacts& f) { f.X_BO.translation().z() = kBoardTop - 0.30; }).failed, "rest");
  EXPECT_EQ(judged([](PlacementFacts& f) { f.others[1].moved_m = 0.0101; }).failed, "others_moved");
  EXPECT_EQ(judged([](PlacementFacts& f) { f.others[1].moved_m = 0.0101; }).most_moved, "D_0");
  EXPECT_TRUE(judged([](PlacementFacts& f) { f.others[1].moved_m = 0.0099; }).success);
  EXPECT_EQ(judged([](PlacementFacts& f) { f.peak_press_n = kPressThresholdN + 0.01; }).failed, "press");
}

TEST(PlacementJudgeTest, NonFiniteFactsAreNamed) {
  PlacementFacts f = GoodPlacement();
  f.peak_press_n = std::nan("");
  try {
    JudgePlacement(f);
    FAIL() << "no error";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("peak_press_n"), std::string::npos) << e.what();
  }
  f = GoodPlacement();
  f.others[0].moved_m = INFINITY;
  EXPECT_THROW(JudgePlacement(f), RestockError);
}

// A target that went through every stage and was placed well.
TargetFacts Succeeded() {
  TargetFacts f;
  f.recognized = f.right_cluster = f.localized = true;
  f.executed = true;
  f.verdict = JudgePlacement(GoodPlacement());
  return f;
}

TEST(PlacementJudgeTest, EachFailureGetsTheFirstCauseTheTaskMeets) {
  auto cause = [](auto edit) {
    TargetFacts f = Succeeded();
    edit(f);
    return std::string(ToString(AssignCause(f)));
  };
  EXPECT_EQ(cause([](TargetFacts&) {}), "none");
  EXPECT_EQ(cause([](TargetFacts& f) { f.recognized = false; f.executed = false; }), "not_recognized");
  // The wrong product taken: the target itself stays on the tray.
  EXPECT_EQ(cause([](TargetFacts& f) {
              f.right_cluster = false;
              f.verdict.success = false;
              f.verdict.failed = "rest";
            }),
            "not_recognized");
  // An off pose that still placed well is a success; one that then fails is not_localized.
  EXPECT_EQ(cause([](TargetFacts& f) { f.localized = false; }), "none");
  EXPECT_EQ(cause([](TargetFacts& f) { f.localized = false; f.stop = ExecutionStop::kNoContact; }), "not_localized");
  EXPECT_EQ(cause([](TargetFacts& f) { f.plan_failure = TargetFacts::PlanFailure::kNoGrasp; f.executed = false; }),
            "no_grasp");
  EXPECT_EQ(cause([](TargetFacts& f) { f.plan_failure = TargetFacts::PlanFailure::kNoPlan; f.executed = false; }),
            "no_plan");
  EXPECT_EQ(cause([](TargetFacts& f) { f.stop = ExecutionStop::kCommandRejected; }), "no_plan");
  // A press is met before whatever it caused (here the grasp lost after it).
  EXPECT_EQ(cause([](TargetFacts& f) { f.peak_press_n = 2; f.stop = ExecutionStop::kGraspLost; }), "collision");
  EXPECT_EQ(cause([](TargetFacts& f) { f.stop = ExecutionStop::kTrackingError; }), "collision");
  EXPECT_EQ(cause([](TargetFacts& f) { f.stop = ExecutionStop::kLinkLost; }), "link_lost");
  EXPECT_EQ(cause([](TargetFacts& f) { f.stop = ExecutionStop::kBadReading; }), "link_lost");
  EXPECT_EQ(cause([](TargetFacts& f) { f.timed_out = true; }), "timeout");
  EXPECT_EQ(cause([](TargetFacts& f) { f.stop = ExecutionStop::kGraspLost; }), "dropped");
  // Completed, placed wrong: slipped if it moved in the grasp beyond half the tolerances.
  auto misplaced = [](double slip_m, double slip_deg) {
    return [slip_m, slip_deg](TargetFacts& f) {
      PlacementFacts p = GoodPlacement();
      p.X_BO.translation().x() += 0.03;
      f.verdict = JudgePlacement(p);
      f.slip_m = slip_m;
      f.slip_deg = slip_deg;
    };
  };
  EXPECT_EQ(cause(misplaced(0.011, 0)), "slipped");
  EXPECT_EQ(cause(misplaced(0, 6)), "slipped");
  EXPECT_EQ(cause(misplaced(0.002, 1)), "misplaced");
}

}  // namespace
}  // namespace restock
