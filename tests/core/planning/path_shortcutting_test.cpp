#include "core/planning/path_shortcutting.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/planning/joint_path.h"

namespace restock {
namespace {

// A point in the plane outside a disc of radius 0.3 at the origin, and a wasteful valid path
// around it: 25 vertices on a half circle of radius 0.6 from (-1, 0) to (1, 0).
const StateTest kOutsideDisc = [](const VecX& q) { return q.norm() > 0.3; };
std::vector<VecX> WideDetour() {
  std::vector<VecX> path = {Eigen::Vector2d(-1, 0)};
  for (int k = 0; k <= 24; ++k) {
    const double a = M_PI * (1 - k / 24.0);
    path.push_back(Eigen::Vector2d(0.6 * std::cos(a), 0.6 * std::sin(a)));
  }
  path.push_back(Eigen::Vector2d(1, 0));
  return path;
}

// Shortcuts keep the ends and validity, drop vertices and length; the tightest detour (two
// tangents and the arc between them, about 2.31) bounds the length from below.
TEST(PathShortcuttingTest, ShorterValidFewerVertices) {
  const std::vector<VecX> before = WideDetour();
  ASSERT_TRUE(PathPasses(before, 0.005, kOutsideDisc));
  const std::vector<VecX> after = ShortcutPath(before, 0.005, kOutsideDisc);
  EXPECT_EQ(after.front(), before.front());
  EXPECT_EQ(after.back(), before.back());
  EXPECT_TRUE(PathPasses(after, 0.005, kOutsideDisc));
  EXPECT_LT(after.size(), before.size());
  const double tight = 2 * std::sqrt(1 - 0.09) + 0.3 * (M_PI - 2 * std::acos(0.3));
  EXPECT_LT(JointPathLength(after), JointPathLength(before) - 0.3);
  EXPECT_GE(JointPathLength(after), tight - 1e-9);
}

TEST(PathShortcuttingTest, TheSameSeedGivesTheSamePath) {
  ShortcutConfig c;
  c.seed = 7;
  const auto a = ShortcutPath(WideDetour(), 0.005, kOutsideDisc, c);
  const auto b = ShortcutPath(WideDetour(), 0.005, kOutsideDisc, c);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]);
}

// Out of time before it starts, the path comes back as it was.
TEST(PathShortcuttingTest, APassedDeadlineLeavesThePath) {
  const auto before = WideDetour();
  const auto after = ShortcutPath(before, 0.005, kOutsideDisc, {}, Budget::WallTime(1e-9));
  ASSERT_EQ(after.size(), before.size());
  for (size_t k = 0; k < after.size(); ++k) EXPECT_EQ(after[k], before[k]);
}

}  // namespace
}  // namespace restock
