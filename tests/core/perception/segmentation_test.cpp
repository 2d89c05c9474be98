#include "core/perception/segmentation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/perception/features.h"

namespace restock {
namespace {

// A synthetic scene: a 0.6 x 0.6 m table at z = 0 (3 mm grid) with two boxes standing on it.
PointCloud TableWithTwoBoxes() {
  PointCloud c;
  auto add = [&](float x, float y, float z) { c.points.emplace_back(x, y, z); };
  for (float x = 0.2f; x < 0.8f; x += 0.003f)
    for (float y = -0.3f; y < 0.3f; y += 0.003f) add(x, y, 0);
  auto box = [&](float cx, float cy, float sx, float sy, float h) {
    for (float z = 0.003f; z <= h; z += 0.003f)
      for (float t = -0.5f; t <= 0.5f; t += 0.02f) {
        add(cx + t * sx, cy - sy / 2, z);
        add(cx + t * sx, cy + sy / 2, z);
        add(cx - sx / 2, cy + t * sy, z);
        add(cx + sx / 2, cy + t * sy, z);
      }
    for (float u = -0.5f; u <= 0.5f; u += 0.05f)
      for (float v = -0.5f; v <= 0.5f; v += 0.05f) add(cx + u * sx, cy + v * sy, h);
  };
  box(0.4f, -0.1f, 0.08f, 0.06f, 0.10f);
  box(0.6f, 0.15f, 0.05f, 0.05f, 0.16f);
  c.width = static_cast<int>(c.points.size());
  c.height = 1;
  return c;
}

PipelineConfig TableConfig() {
  PipelineConfig c;
  c.pass_through.min = Eigen::Vector3d(0.1, -0.5, -0.1);
  c.pass_through.max = Eigen::Vector3d(0.9, 0.5, 0.5);
  c.pass_through.prefilter_leaf_m = 0;
  c.cluster.min_points = 50;
  return c;
}

TEST(SegmentationTest, FindsTheTableAndTheTwoBoxesOnIt) {
  const PipelineConfig c = TableConfig();
  auto kept = PassThrough(TableWithTwoBoxes(), c.pass_through);
  ASSERT_TRUE(kept.ok());
  auto plane = SegmentPlane(kept.value(), c.plane, Eigen::Vector3f::UnitZ(), 1);
  ASSERT_TRUE(plane.ok()) << plane.error().message;
  EXPECT_NEAR(plane.value().coefficients.z(), 1.0, 1e-3);  // z = 0, normal up
  EXPECT_NEAR(plane.value().coefficients.w(), 0.0, 1e-3);
  auto clusters = ExtractClusters(plane.value().above, c.cluster);
  ASSERT_TRUE(clusters.ok()) << clusters.error().message;
  ASSERT_EQ(clusters.value().size(), 2u);
  for (const auto& cl : clusters.value()) {
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const auto& p : cl) mean += p;
    mean /= cl.size();
    const bool first = (mean.head<2>() - Eigen::Vector2f(0.4f, -0.1f)).norm() < 0.02f;
    const bool second = (mean.head<2>() - Eigen::Vector2f(0.6f, 0.15f)).norm() < 0.02f;
    EXPECT_TRUE(first || second) << mean.transpose();
  }
}

TEST(SegmentationTest, EachStageNamesWhatIsMissing) {
  const PipelineConfig c = TableConfig();
  PointCloud all_nan;
  all_nan.points.assign(100, Eigen::Vector3f::Constant(NAN));
  auto r1 = PassThrough(all_nan, c.pass_through);
  ASSERT_FALSE(r1.ok());
  EXPECT_NE(r1.error().message.find("no finite point"), std::string::npos);

  PointCloud far;
  far.points.assign(100, Eigen::Vector3f(5, 5, 5));
  auto r2 = PassThrough(far, c.pass_through);
  ASSERT_FALSE(r2.ok());
  EXPECT_NE(r2.error().message.find("inside the box"), std::string::npos);

  auto r3 = SegmentPlane(Points(10, Eigen::Vector3f::Zero()), c.plane, Eigen::Vector3f::UnitZ(), 1);
  ASSERT_FALSE(r3.ok());
  EXPECT_NE(r3.error().message.find("too few"), std::string::npos);

  auto r4 = ExtractClusters({}, c.cluster);
  ASSERT_FALSE(r4.ok());
  EXPECT_NE(r4.error().message.find("nothing stands on the support plane"), std::string::npos);

  Points sparse;
  for (int i = 0; i < 20; ++i) sparse.emplace_back(0.1f * i, 0, 0.05f);  // 10 cm apart: no cluster
  auto r5 = ExtractClusters(sparse, c.cluster);
  ASSERT_FALSE(r5.ok());
  EXPECT_NE(r5.error().message.find("no cluster of at least"), std::string::npos);

  OrientedCloud tiny;
  tiny.points.assign(3, Eigen::Vector3f::Zero());
  auto r6 = PrepareForMatching(tiny, c, Eigen::Vector3f::Zero());
  ASSERT_FALSE(r6.ok());
  EXPECT_NE(r6.error().message.find("MLS"), std::string::npos);
}

}  // namespace
}  // namespace restock
