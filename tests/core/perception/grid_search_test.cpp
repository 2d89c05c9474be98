#include "core/perception/grid_search.h"

#include <gtest/gtest.h>
#include <pcl/point_types.h>
#include <pcl/search/brute_force.h>

#include <random>

namespace restock {
namespace {

// A surface-like cloud (two box faces) plus scattered points, as the pipeline sees.
pcl::PointCloud<pcl::PointXYZ>::Ptr TestCloud(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 0.2f), noise(-0.001f, 0.001f);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 3000; ++i) cloud->push_back(pcl::PointXYZ(u(rng), u(rng), noise(rng)));
  for (int i = 0; i < 2000; ++i) cloud->push_back(pcl::PointXYZ(noise(rng), u(rng), u(rng)));
  for (int i = 0; i < 200; ++i) cloud->push_back(pcl::PointXYZ(u(rng) * 3 - 0.2f, u(rng), u(rng) * 2));
  return cloud;
}

std::vector<pcl::PointXYZ> Queries(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-0.3f, 0.8f);  // inside, near and well outside the cloud
  std::vector<pcl::PointXYZ> q;
  for (int i = 0; i < 300; ++i) q.emplace_back(u(rng), u(rng), u(rng));
  return q;
}

TEST(GridSearchTest, NearestNeighboursMatchBruteForce) {
  const auto cloud = TestCloud(1);
  pcl::search::BruteForce<pcl::PointXYZ> brute(true);
  brute.setInputCloud(cloud);
  for (float cell : {0.004f, 0.01f, 0.05f}) {
    GridSearch<pcl::PointXYZ> grid(cell);
    grid.setInputCloud(cloud);
    for (int k : {1, 7, 50}) {
      for (const auto& q : Queries(2)) {
        pcl::Indices gi, bi;
        std::vector<float> gd, bd;
        ASSERT_EQ(grid.nearestKSearch(q, k, gi, gd), k);
        brute.nearestKSearch(q, k, bi, bd);
        // The same distances (ties may order indices differently).
        for (int j = 0; j < k; ++j) ASSERT_NEAR(gd[j], bd[j], 1e-9f) << "cell " << cell << " k " << k << " j " << j;
      }
    }
  }
}

TEST(GridSearchTest, RadiusSearchFindsExactlyThePointsInTheBall) {
  const auto cloud = TestCloud(3);
  pcl::search::BruteForce<pcl::PointXYZ> brute(true);
  brute.setInputCloud(cloud);
  GridSearch<pcl::PointXYZ> grid(0.01f);
  grid.setInputCloud(cloud);
  for (double r : {0.003, 0.012, 0.04}) {
    for (const auto& q : Queries(4)) {
      pcl::Indices gi, bi;
      std::vector<float> gd, bd;
      grid.radiusSearch(q, r, gi, gd);
      brute.radiusSearch(q, r, bi, bd);
      std::sort(gi.begin(), gi.end());
      std::sort(bi.begin(), bi.end());
      ASSERT_EQ(gi, bi) << "radius " << r;
    }
  }
}

TEST(GridSearchTest, NearestWithinADistanceAndIndicesAreHonoured) {
  const auto cloud = TestCloud(5);
  auto subset = pcl::make_shared<pcl::Indices>();
  for (int i = 0; i < static_cast<int>(cloud->size()); i += 3) subset->push_back(i);
  GridSearch<pcl::PointXYZ> grid(0.01f);
  grid.setInputCloud(cloud, subset);
  for (const auto& q : Queries(6)) {
    pcl::Indices idx;
    std::vector<float> d2;
    grid.nearestKSearch(q, 1, idx, d2);
    ASSERT_EQ(idx.size(), 1u);
    EXPECT_EQ(idx[0] % 3, 0);  // only indexed points are candidates
    int near = -1;
    float near_d2 = 0;
    const bool found = grid.Nearest(q.getVector3fMap(), 0.02f, near, near_d2);
    EXPECT_EQ(found, d2[0] <= 0.02f * 0.02f);
    if (found) {
      EXPECT_FLOAT_EQ(near_d2, d2[0]);
    }
  }
  // NaN queries and empty clouds give nothing, not a crash.
  pcl::Indices idx;
  std::vector<float> d2;
  EXPECT_EQ(grid.nearestKSearch(pcl::PointXYZ(NAN, 0, 0), 3, idx, d2), 0);
  GridSearch<pcl::PointXYZ> empty(0.01f);
  empty.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>());
  EXPECT_EQ(empty.nearestKSearch(pcl::PointXYZ(0, 0, 0), 3, idx, d2), 0);
  EXPECT_EQ(empty.radiusSearch(pcl::PointXYZ(0, 0, 0), 0.1, idx, d2), 0);
}

}  // namespace
}  // namespace restock
