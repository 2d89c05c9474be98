#include "core/geometry/depth_filters.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/expected.h"

namespace restock {
namespace {

DepthImage Wall(int w, int h, float z) {
  DepthImage d;
  d.intrinsics = IntrinsicsFromFovy(w, h, 58);
  d.depth_m.assign(static_cast<size_t>(w) * h, z);
  return d;
}

// A flying pixel, a 3-pixel veil and a 30-pixel patch hang in front of a wall: the filter drops
// the regions of at most 20 pixels, keeps the patch and every wall pixel.
TEST(DepthFiltersTest, SmallRegionsSeparatedInDepthAreRemoved) {
  const int w = 60, h = 40;
  DepthImage d = Wall(w, h, 1.0f);
  d.depth_m[10 * w + 10] = 0.7f;                                   // a lone flying pixel
  for (int u = 20; u < 23; ++u) d.depth_m[10 * w + u] = 0.8f + 0.005f * (u - 20);  // a veil, joined
  for (int v = 25; v < 30; ++v)
    for (int u = 30; u < 36; ++u) d.depth_m[v * w + u] = 0.6f;     // a real 6 x 5 surface
  EXPECT_EQ(FilterSpeckles(d, 20, 0.015), 4u);
  EXPECT_TRUE(std::isnan(d.depth_m[10 * w + 10]));
  for (int u = 20; u < 23; ++u) EXPECT_TRUE(std::isnan(d.depth_m[10 * w + u]));
  EXPECT_FLOAT_EQ(d.depth_m[27 * w + 32], 0.6f);
  EXPECT_FLOAT_EQ(d.depth_m[0], 1.0f);
  // Regions are joined by the jump, not by being finite: at 0.25 m per step nothing joins.
  DepthImage e = Wall(4, 1, 1.0f);
  e.depth_m = {0.5f, 0.75f, 1.0f, 1.25f};
  EXPECT_EQ(FilterSpeckles(e, 1, 0.1), 4u);
}

// An organized cloud (a recorded capture) is filtered the same way; an unorganized one is not.
TEST(DepthFiltersTest, OrganizedCloudsAreFilteredByPointDistance) {
  DepthImage d = Wall(300, 200, 1.0f);  // neighbours 5.5 mm apart on the wall
  d.depth_m[5 * 300 + 5] = 0.7f;
  PointCloud cloud = Deproject(d);
  EXPECT_EQ(FilterSpeckles(cloud, 20, 0.015), 1u);
  EXPECT_FALSE(cloud.points[5 * 300 + 5].allFinite());
  EXPECT_TRUE(cloud.points[5 * 300 + 6].allFinite());
  PointCloud flat = Deproject(d);
  flat.width = static_cast<int>(flat.points.size());
  flat.height = 1;
  EXPECT_EQ(FilterSpeckles(flat, 20, 0.015), 0u);
}

// A box edge in front of a wall with a flying pixel between them: the flying pixel and the wall
// pixels within 2 px of something nearer go (of the box: columns 8-9; of the flying pixel: row 1,
// column 7); the box's own edge pixel and the wall farther away stay.
TEST(DepthFiltersTest, VeilsBehindAnEdgeAreRemovedAndTheEdgeStays) {
  DepthImage d = Wall(20, 3, 1.0f);
  for (int v = 0; v < 3; ++v)
    for (int u = 10; u < 20; ++u) d.depth_m[v * 20 + u] = 0.5f;  // the box, right half
  d.depth_m[20 + 9] = 0.75f;                                      // a flying pixel beside its edge
  EXPECT_EQ(RemoveVeils(d, 2, 0.03), 7u);
  EXPECT_TRUE(std::isnan(d.depth_m[20 + 9]));
  EXPECT_TRUE(std::isnan(d.depth_m[20 + 8]));
  EXPECT_TRUE(std::isnan(d.depth_m[20 + 7]));
  EXPECT_FLOAT_EQ(d.depth_m[20 + 6], 1.0f);
  EXPECT_FLOAT_EQ(d.depth_m[7], 1.0f);
  EXPECT_FLOAT_EQ(d.depth_m[20 + 10], 0.5f);
  EXPECT_THROW(RemoveVeils(d, -1, 0.03), RestockError);
}

TEST(DepthFiltersTest, BadArgumentsAreRefusedLoudly) {
  DepthImage d = Wall(4, 4, 1.0f);
  EXPECT_THROW(FilterSpeckles(d, -1, 0.01), RestockError);
  EXPECT_THROW(FilterSpeckles(d, 10, 0), RestockError);
  EXPECT_THROW(FilterSpeckles(d, 10, std::nan("")), RestockError);
  EXPECT_EQ(FilterSpeckles(d, 0, 0.01), 0u);  // 0 keeps everything
}

}  // namespace
}  // namespace restock
