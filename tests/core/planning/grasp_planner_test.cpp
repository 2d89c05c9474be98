#include "core/planning/grasp_planner.h"

#include <gtest/gtest.h>

#include "tests/build_paths.h"

namespace restock {
namespace {


ProductSpec Spec(int set, const std::string& label) {
  return *LoadCatalog(CatalogPath(restock::testing::AssetsDir(), set)).value().Find(label);
}

// Catalog extents come from float mesh vertices: 1 um is far below any grasp tolerance.
constexpr double kExtentTol = 1e-6;

// E is 90 x 45 x 190 mm: only its two 45 mm ends fit the gripper; the one nearer the base wins,
// and the TCP goes in past it to the middle (the 45 mm grasp depth is half of E's 90 mm), so the
// pads press the side faces.
TEST(GraspPlannerTest, BoxIsTakenAtTheNearestFaceThatFitsApproachingInwards) {
  const ProductSpec e = Spec(2, "E");
  const Pose X_BO = PoseFromXyzYaw(Vec3(0.5, 0.0, -0.15), 0.0);
  const auto c = GraspCandidates(e, X_BO);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.value().size(), 6u);  // the 90 mm sides are dropped; each end level, then pitched twice
  const Pose& first = c.value()[0].X_BG;
  EXPECT_EQ(c.value()[0].pitch_deg, 0);
  EXPECT_NEAR(first.translation().x(), 0.5 - 0.045 + 0.045, kExtentTol);  // the -x end, nearer the base
  EXPECT_NEAR(c.value()[0].depth_m, 0.045, kExtentTol);
  EXPECT_NEAR(first.translation().y(), 0.0, kExtentTol);
  EXPECT_NEAR(first.translation().z(), -0.15 + 0.19 - 0.01 - 0.0125, kExtentTol);  // high, pad inside
  EXPECT_LT((first.linear().col(0) - Vec3::UnitX()).norm(), kExtentTol);  // approach into the product
  EXPECT_LT((first.linear().col(2) - Vec3::UnitZ()).norm(), kExtentTol);
  EXPECT_NEAR(first.linear().determinant(), 1.0, kExtentTol);
  EXPECT_NEAR(c.value()[0].across_m, 0.045, kExtentTol);
  EXPECT_NEAR(c.value()[3].X_BG.translation().x(), 0.5 + 0.045 - 0.045, kExtentTol);
  EXPECT_LT((c.value()[3].X_BG.linear().col(0) + Vec3::UnitX()).norm(), kExtentTol);
  EXPECT_EQ(c.value()[3].pitch_deg, 0);
}

// A pitched grasp turns about the closing axis through the TCP: the fingers close along the same
// horizontal y at the same point (the centre of mass stays under the pads), and the approach dips
// by the pitch, so the palm, 55 mm behind the TCP, rises above the product's top.
TEST(GraspPlannerTest, PitchedGraspsTurnAboutTheClosingAxisThroughTheTcp) {
  const ProductSpec e = Spec(2, "E");
  const auto c = GraspCandidates(e, PoseFromXyzYaw(Vec3(0.5, 0.0, -0.15), 0.0));
  ASSERT_TRUE(c.ok());
  const GraspCandidate &level = c.value()[0], &pitched = c.value()[1];
  EXPECT_EQ(pitched.pitch_deg, 30);
  EXPECT_NE(pitched.rule.find("pitch 30"), std::string::npos);
  EXPECT_LT((pitched.X_BG.linear().col(1) - level.X_BG.linear().col(1)).norm(), kExtentTol);
  EXPECT_NEAR(pitched.X_BG.linear().col(0).z(), -std::sin(30 * M_PI / 180), kExtentTol);
  EXPECT_NEAR(pitched.X_BG.linear().determinant(), 1.0, kExtentTol);
  EXPECT_LT((pitched.X_BG.translation() - level.X_BG.translation()).norm(), kExtentTol);
  // The palm's front face (55 mm behind the TCP, 50 mm tall along the grasp's z) at 50 deg: its
  // lower edge stays above E's top, which a turn about the face point cut 11 mm into.
  const GraspCandidate& steep = c.value()[2];
  ASSERT_EQ(steep.pitch_deg, 50);
  const Vec3 palm_low = steep.X_BG * Vec3(-0.055, 0, -0.025);
  EXPECT_GT(palm_low.z(), -0.15 + 0.19);
  GraspPlannerConfig level_only;
  level_only.pitches_deg = {0};
  EXPECT_EQ(GraspCandidates(e, PoseFromXyzYaw(Vec3(0.5, 0.0, -0.15), 0.0), level_only).value().size(), 2u);
}

TEST(GraspPlannerTest, TurnedBoxIsApproachedAcrossItsNarrowSide) {
  const ProductSpec e = Spec(2, "E");
  const auto c = GraspCandidates(e, PoseFromXyzYaw(Vec3(0.5, 0.2, -0.15), M_PI / 2));
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.value().size(), 6u);
  for (const auto& g : c.value())
    EXPECT_NEAR(std::fabs(g.X_BG.linear().col(0).y()), std::cos(g.pitch_deg * M_PI / 180), kExtentTol);
  // The nearer end is the one at y = 0.2 - 0.045.
  EXPECT_NEAR(c.value()[0].X_BG.translation().y(), 0.2 - 0.045 + 0.045, kExtentTol);
}

TEST(GraspPlannerTest, GraspDepthIsHalfTheProductAtMostAndChecked) {
  const ProductSpec e = Spec(2, "E");
  const Pose X_BO = PoseFromXyzYaw(Vec3(0.5, 0.0, -0.15), 0.0);
  GraspPlannerConfig deep, shallow;
  deep.grasp_depth_m = 0.2;  // deeper than the product: the TCP stops at its middle
  const auto c = GraspCandidates(e, X_BO, deep);
  ASSERT_TRUE(c.ok());
  EXPECT_NEAR(c.value()[0].depth_m, 0.045, kExtentTol);
  EXPECT_NEAR(c.value()[0].X_BG.translation().x(), 0.5, kExtentTol);
  shallow.grasp_depth_m = 0.02;  // shallower than half: taken as asked
  const auto s = GraspCandidates(e, X_BO, shallow);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.value()[0].X_BG.translation().x(), 0.5 - 0.045 + 0.02, kExtentTol);
  GraspPlannerConfig bad;
  bad.grasp_depth_m = -0.01;
  const auto refused = GraspCandidates(e, X_BO, bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("grasp_depth_m"), std::string::npos);
}

TEST(GraspPlannerTest, CylinderFrontallyWhenFarInclinedWhenNear) {
  const ProductSpec k = Spec(2, "K");  // 50 mm diameter
  const auto far = GraspCandidates(k, PoseFromXyzYaw(Vec3(0.6, 0.2, -0.15), 0.7));
  ASSERT_TRUE(far.ok());
  ASSERT_FALSE(far.value().empty());
  const Vec3 frontal = Vec3(0.6, 0.2, 0).normalized();
  const Pose& g = far.value()[0].X_BG;
  EXPECT_LT((g.linear().col(0) - frontal).norm(), kExtentTol);  // straight from the base
  // The TCP on the axis: the pads close on a diameter.
  EXPECT_LT((Vec3(g.translation().x(), g.translation().y(), 0) - Vec3(0.6, 0.2, 0)).norm(), kExtentTol);
  EXPECT_NEAR(far.value()[0].depth_m, 0.025, kExtentTol);
  const auto near = GraspCandidates(k, PoseFromXyzYaw(Vec3(0.3, 0.1, -0.15), 0));
  ASSERT_TRUE(near.ok());
  const Vec3 frontal_near = Vec3(0.3, 0.1, 0).normalized();
  const double first_angle = std::acos(std::clamp(near.value()[0].X_BG.linear().col(0).dot(frontal_near), -1.0, 1.0));
  EXPECT_NEAR(first_angle * 180 / M_PI, 60, 1e-6);  // the widest inclination first
}

// Pitched grasps of a cylinder keep the TCP on its axis, so the pads close on a diameter (a chord
// would let the squeeze push it out).
TEST(GraspPlannerTest, PitchedCylinderGraspsKeepTheTcpOnTheAxis) {
  const ProductSpec k = Spec(2, "K");  // 50 mm across, 160 mm high
  const Vec3 axis(0.45, -0.1, -0.15);
  const auto c = GraspCandidates(k, PoseFromXyzYaw(axis, 0.4));
  ASSERT_TRUE(c.ok());
  int pitched = 0;
  for (const auto& g : c.value()) {
    pitched += g.pitch_deg > 0;
    const Vec3 p = g.X_BG.translation();
    EXPECT_LT(Vec3(p.x() - axis.x(), p.y() - axis.y(), 0).norm(), kExtentTol) << g.rule;
    // As low as a turn about the surface point would put it: the radius times the pitch's sine.
    EXPECT_NEAR(p.z(), -0.15 + 0.16 - 0.01 - 0.0125 - 0.025 * std::sin(g.pitch_deg * M_PI / 180), kExtentTol) << g.rule;
    EXPECT_NEAR(g.X_BG.linear().col(1).z(), 0, kExtentTol) << g.rule;  // the fingers close level
  }
  EXPECT_GT(pitched, 0);
}

TEST(GraspPlannerTest, FixedFrameTooWideAndFeasibilityFilter) {
  const ProductSpec spray = Spec(1, "spray_bottle");
  const Pose X_BO = PoseFromXyzYaw(Vec3(0.5, -0.1, -0.15), 0.3);
  const auto fixed = GraspCandidates(spray, X_BO);
  ASSERT_TRUE(fixed.ok());
  ASSERT_EQ(fixed.value().size(), 1u);
  EXPECT_TRUE(fixed.value()[0].X_BG.isApprox(X_BO * *spray.X_OG, kExtentTol));
  // H is 66 mm across: no grasp fits the gripper, and PlanGrasp says so.
  const auto wide = PlanGrasp(Spec(2, "H"), X_BO, [](const Pose&) { return true; });
  ASSERT_FALSE(wide.ok());
  EXPECT_NE(wide.error().message.find("none of the 0 grasps of 'H'"), std::string::npos);
  // The first candidate unreachable: the second is returned.
  const ProductSpec e = Spec(2, "E");
  const Pose X_E = PoseFromXyzYaw(Vec3(0.5, 0.0, -0.15), 0.0);
  const auto second = PlanGrasp(e, X_E, [](const Pose& X) { return X.linear().col(0).x() < 0; });
  ASSERT_TRUE(second.ok());
  EXPECT_LT((second.value().X_BG.linear().col(0) + Vec3::UnitX()).norm(), kExtentTol);  // from the far end
  Pose nan = X_E;
  nan.translation().x() = std::nan("");
  EXPECT_FALSE(GraspCandidates(e, nan).ok());
}

}  // namespace
}  // namespace restock
