#include "core/catalog/product_symmetry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace restock {
namespace {

ProductSpec Box(const Vec3& size) {
  ProductSpec s;
  s.symmetry = Symmetry::kBox;
  ShapePart p;
  p.size = size;
  s.parts = {p};
  s.bounds = Eigen::AlignedBox3d(Vec3(-size.x() / 2, -size.y() / 2, 0), Vec3(size.x() / 2, size.y() / 2, size.z()));
  return s;
}

// The largest distance from any of a's bounding-box corners to the nearest of b's: zero when
// both poses put the box in the same place.
double CornerMismatch(const ProductSpec& s, const Pose& a, const Pose& b) {
  double worst = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 pa = a * s.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    double nearest = 1e9;
    for (int k = 0; k < 8; ++k)
      nearest = std::min(nearest, (pa - b * s.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k))).norm());
    worst = std::max(worst, nearest);
  }
  return worst;
}

// A 90 x 45 x 190 mm box found upside down (origin at its top, z down) is the same box standing:
// the upright equivalent has z up, its origin at the base, and occupies the same space.
TEST(ProductSymmetryTest, UpsideDownBoxStandsUp) {
  const ProductSpec box = Box(Vec3(0.09, 0.045, 0.19));
  Pose down = Pose::Identity();
  down.linear() = (Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, Vec3::UnitX())).toRotationMatrix();
  down.translation() = Vec3(0.5, -0.3, -0.15 + 0.19);
  const Pose up = UprightEquivalent(box, down);
  EXPECT_NEAR(up.linear()(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(up.translation().z(), -0.15, 1e-12);
  EXPECT_LT(CornerMismatch(box, down, up), 1e-12);
  // Already upright: unchanged.
  EXPECT_TRUE(UprightEquivalent(box, up).isApprox(up, 1e-12));
  // Twelve rotations map a box with two equal sides onto itself, four a general one (less identity).
  EXPECT_EQ(BoxSymmetries(Vec3(0.07, 0.07, 0.2)).size(), 7u);
  EXPECT_EQ(BoxSymmetries(Vec3(0.09, 0.045, 0.19)).size(), 3u);
}

// A plain cylinder turns over about its centre; a product whose ends differ (a bottle: two
// parts) and one without symmetry are returned as given.
TEST(ProductSymmetryTest, CylindersTurnOverBottlesDoNot) {
  ProductSpec can;
  can.symmetry = Symmetry::kAxisymmetric;
  ShapePart c;
  c.type = ShapePart::Type::kCylinder;
  c.radius = 0.033;
  c.height = 0.12;
  can.parts = {c};
  can.bounds = Eigen::AlignedBox3d(Vec3(-0.033, -0.033, 0), Vec3(0.033, 0.033, 0.12));
  Pose down = Pose::Identity();
  down.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitY()).toRotationMatrix();
  down.translation() = Vec3(0.4, 0.1, 0.12);
  const Pose up = UprightEquivalent(can, down);
  EXPECT_NEAR(up.linear()(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(up.translation().z(), 0.0, 1e-12);
  ProductSpec bottle = can;
  bottle.parts.push_back(c);
  EXPECT_TRUE(UprightEquivalent(bottle, down).isApprox(down));
  ProductSpec odd = can;
  odd.symmetry = Symmetry::kNone;
  EXPECT_TRUE(UprightEquivalent(odd, down).isApprox(down));
}

}  // namespace
}  // namespace restock
