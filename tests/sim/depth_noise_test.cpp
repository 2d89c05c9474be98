#include "sim/depth_noise.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

namespace restock {
namespace {

DepthImage Flat(double z, int w = 200, int h = 150) {
  DepthImage d;
  d.intrinsics = IntrinsicsFromFovy(w, h, 58);
  d.depth_m.assign(static_cast<size_t>(w) * h, static_cast<float>(z));
  return d;
}

TEST(DepthNoiseTest, AxialNoiseHasTheStereoRmsOfItsDistance) {
  DepthNoiseConfig n;
  n.dropout_fraction = 0;
  for (double z : {0.4, 0.9, 1.5}) {
    DepthImage d = Flat(z);
    ApplyDepthNoise(d, n, 7);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (float v : d.depth_m) {
      if (!std::isfinite(v)) continue;
      sum += v - z;
      sum2 += (v - z) * (v - z);
      ++count;
    }
    const double sigma = StereoDepthSigma(z, d.intrinsics.fx, n);
    const double rms = std::sqrt(sum2 / count);
    // With N samples the sample RMS is within 4 sigma / sqrt(2N) of the true one; mean unbiased.
    EXPECT_NEAR(rms, sigma, 4 * sigma / std::sqrt(2.0 * count)) << z;
    EXPECT_NEAR(sum / count, 0.0, 4 * sigma / std::sqrt(count)) << z;
  }
}

TEST(DepthNoiseTest, EdgesAndOutOfRangeBecomeInvalid) {
  DepthNoiseConfig n;
  n.dropout_fraction = 0;
  DepthImage d = Flat(1.0);
  const int w = d.intrinsics.width;
  for (int v = 0; v < d.intrinsics.height; ++v)
    for (int u = w / 2; u < w; ++u) d.depth_m[v * w + u] = 0.5f;  // a step of 0.5 m
  d.depth_m[0] = 0.05f;                                          // closer than min range
  ApplyDepthNoise(d, n, 3);
  EXPECT_TRUE(std::isnan(d.depth_m[0]));
  EXPECT_TRUE(std::isnan(d.at(w / 2 - 1, 50)));  // both sides of the jump
  EXPECT_TRUE(std::isnan(d.at(w / 2, 50)));
  EXPECT_TRUE(std::isfinite(d.at(w / 4, 50)));
}

TEST(DepthNoiseTest, SameSeedSameImageOtherSeedOtherImage) {
  DepthNoiseConfig n;
  DepthImage a = Flat(0.8), b = Flat(0.8), c = Flat(0.8);
  ApplyDepthNoise(a, n, 11);
  ApplyDepthNoise(b, n, 11);
  ApplyDepthNoise(c, n, 12);
  int diff_ab = 0, diff_ac = 0;
  for (size_t i = 0; i < a.depth_m.size(); ++i) {
    diff_ab += !(a.depth_m[i] == b.depth_m[i] || (std::isnan(a.depth_m[i]) && std::isnan(b.depth_m[i])));
    diff_ac += a.depth_m[i] != c.depth_m[i];
  }
  EXPECT_EQ(diff_ab, 0);
  EXPECT_GT(diff_ac, 1000);
}

TEST(DepthNoiseTest, ThreadCountDoesNotChangeTheImage) {
  DepthNoiseConfig n;
  DepthImage one = Flat(0.8, 640, 480), two = Flat(0.8, 640, 480);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  ApplyDepthNoise(one, n, 5);
  omp_set_num_threads(std::max(2, threads));
  ApplyDepthNoise(two, n, 5);
  omp_set_num_threads(threads);
  for (size_t i = 0; i < one.depth_m.size(); ++i)
    ASSERT_TRUE(one.depth_m[i] == two.depth_m[i] || (std::isnan(one.depth_m[i]) && std::isnan(two.depth_m[i])))
        << "pixel " << i;
}

TEST(DepthNoiseTest, DisabledLeavesTheImageUntouched) {
  DepthNoiseConfig n;
  n.enabled = false;
  DepthImage d = Flat(0.05);
  ApplyDepthNoise(d, n, 1);
  EXPECT_FLOAT_EQ(d.depth_m[0], 0.05f);
}

}  // namespace
}  // namespace restock
