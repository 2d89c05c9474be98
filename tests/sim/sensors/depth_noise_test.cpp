#include "sim/sensors/depth_noise.h"

#include "core/catalog/product_catalog.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include <Eigen/Geometry>

namespace restock {
namespace {

DepthImage Flat(double z, int w = 200, int h = 150) {
  DepthImage d;
  d.intrinsics = IntrinsicsFromFovy(w, h, 58);
  d.depth_m.assign(static_cast<size_t>(w) * h, static_cast<float>(z));
  return d;
}

DepthNoiseConfig Simple() {
  DepthNoiseConfig n;
  n.model = DepthNoiseModel::kSimple;
  return n;
}

// The stereo model with only the disparity noise on: no holes, veils, shadows or quantisation.
DepthNoiseConfig NoiseOnly() {
  DepthNoiseConfig n;
  n.dropout_fraction = 0;
  n.veil_px = 0;
  n.stereo_shadow = false;
  n.disparity_step_px = 0;
  n.depth_unit_m = 0;
  n.grazing_start_deg = n.grazing_end_deg = 90;
  return n;
}

// A plane through (0, 0, z0) turned by `tilt` about the camera's y axis, rendered exactly.
DepthImage TiltedPlane(double z0, double tilt, int w = 400, int h = 300) {
  DepthImage d = Flat(z0, w, h);
  const CameraIntrinsics& K = d.intrinsics;
  const Eigen::Vector3d normal(std::sin(tilt), 0, -std::cos(tilt));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1);
      const double z = normal.dot(Eigen::Vector3d(0, 0, z0)) / normal.dot(ray);
      d.depth_m[static_cast<size_t>(v) * w + u] = z > 0 && z < 5 ? static_cast<float>(z) : NAN;  // else no hit
    }
  return d;
}

// Disparity errors of a noisy image against its clean one, divided by the model's sigma for each
// pixel's true incidence angle (NaN where either is invalid).
std::vector<double> NormalizedDisparityErrors(const DepthImage& clean, const DepthImage& noisy, double tilt,
                                              const DepthNoiseConfig& n) {
  const double fb = clean.intrinsics.fx * n.baseline_m;
  const CameraIntrinsics& K = clean.intrinsics;
  const Eigen::Vector3d normal(std::sin(tilt), 0, -std::cos(tilt));
  std::vector<double> e(clean.depth_m.size(), NAN);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      if (!std::isfinite(noisy.depth_m[i])) continue;
      const Eigen::Vector3d ray((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1);
      const double theta = std::acos(std::fabs(normal.dot(ray.normalized())));
      if (theta > 80 * M_PI / 180) continue;  // far and grazing: a disparity below zero is cut off
      e[i] = (fb / noisy.depth_m[i] - fb / clean.depth_m[i]) / DisparitySigma(theta, n);
    }
  return e;
}

// Head-on, the disparity error's RMS is `subpixel`, so the depth error's is z^2 subpixel / (f b).
// The noise is correlated over about 4 pi sigma_c^2 pixels, which sets the sampling tolerance.
TEST(DepthNoiseTest, StereoNoiseHasTheRmsOfItsDistanceHeadOn) {
  DepthNoiseConfig n = NoiseOnly();
  n.angle_gain = 0;  // a flat image's corners are not head-on
  for (double z : {0.4, 0.9, 1.5}) {
    const DepthImage clean = Flat(z, 400, 300);
    DepthImage d = clean;
    ApplyDepthNoise(d, n, 7);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (float v : d.depth_m) {
      ASSERT_TRUE(std::isfinite(v));
      sum += v - z;
      sum2 += (v - z) * (v - z);
      ++count;
    }
    const double sigma = StereoDepthSigma(z, d.intrinsics.fx, n);
    const double n_eff = count / (1 + 4 * M_PI * n.correlation_px * n.correlation_px * n.correlated_fraction);
    // fb / (fb / z + e) - z = -z^2 e / fb + z^3 e^2 / fb^2 - ...: the second-order bias is z sigma^2 / z^2.
    EXPECT_NEAR(std::sqrt(sum2 / count), sigma, 4 * sigma / std::sqrt(2 * n_eff)) << z;
    EXPECT_NEAR(sum / count, sigma * sigma / z, 4 * sigma / std::sqrt(n_eff)) << z;
  }
}

// Off head-on the disparity RMS grows as 1 + gain theta^2 / (pi/2 - theta)^2 (Nguyen et al. 2012).
TEST(DepthNoiseTest, DisparityNoiseGrowsWithTheSurfaceAngleAsTheModelSays) {
  const DepthNoiseConfig n = NoiseOnly();
  EXPECT_DOUBLE_EQ(DisparitySigma(0, n), n.subpixel_px);
  EXPECT_NEAR(DisparitySigma(M_PI / 3, n), n.subpixel_px * (1 + n.angle_gain * 4), 1e-12);  // theta = 2 (pi/2 - theta)
  for (double tilt_deg : {0.0, 45.0, 60.0}) {
    const double tilt = tilt_deg * M_PI / 180;
    const DepthImage clean = TiltedPlane(0.8, tilt);
    DepthImage d = clean;
    ApplyDepthNoise(d, n, 21);
    double sum2 = 0;
    int count = 0;
    for (double e : NormalizedDisparityErrors(clean, d, tilt, n))
      if (std::isfinite(e)) sum2 += e * e, ++count;
    ASSERT_GT(count, 80000);
    const double n_eff = count / (1 + 4 * M_PI * n.correlation_px * n.correlation_px * n.correlated_fraction);
    EXPECT_NEAR(std::sqrt(sum2 / count), 1.0, 4 / std::sqrt(2 * n_eff)) << tilt_deg << " deg";
  }
}

// The correlated share rho of the disparity noise is white noise blurred by a Gaussian of std
// sigma_c: neighbours k pixels apart correlate by rho exp(-k^2 / (4 sigma_c^2)).
TEST(DepthNoiseTest, DisparityNoiseIsSpatiallyCorrelatedAsTheKernelSays) {
  DepthNoiseConfig n = NoiseOnly();
  n.angle_gain = 0;
  const DepthImage clean = Flat(0.9, 640, 480);
  DepthImage d = clean;
  ApplyDepthNoise(d, n, 5);
  const double fb = clean.intrinsics.fx * n.baseline_m;
  const int w = 640, h = 480;
  std::vector<double> e(d.depth_m.size());
  for (size_t i = 0; i < e.size(); ++i) e[i] = fb / d.depth_m[i] - fb / clean.depth_m[i];
  auto correlation = [&](int lag) {
    double sab = 0, saa = 0, sbb = 0;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u + lag < w; ++u) {
        const double a = e[v * w + u], b = e[v * w + u + lag];
        sab += a * b, saa += a * a, sbb += b * b;
      }
    return sab / std::sqrt(saa * sbb);
  };
  // The sample correlation's error is about 1 / sqrt(N_eff); 0.05 is over four of those here.
  for (int lag : {1, 2, 4, 8}) {
    const double expected = n.correlated_fraction * std::exp(-lag * lag / (4 * n.correlation_px * n.correlation_px));
    EXPECT_NEAR(correlation(lag), expected, 0.05) << "lag " << lag;
  }
}

TEST(DepthNoiseTest, DisparityAndDepthAreQuantised) {
  DepthNoiseConfig n = NoiseOnly();
  n.disparity_step_px = 1.0 / 32;
  const DepthImage clean = Flat(0.7);
  DepthImage d = clean;
  ApplyDepthNoise(d, n, 3);
  const double fb = clean.intrinsics.fx * n.baseline_m;
  for (float z : d.depth_m) {
    const double steps = fb / z / n.disparity_step_px;
    ASSERT_NEAR(steps, std::round(steps), 1e-3);  // float depth carries about 1e-7 relative error
  }
  n.depth_unit_m = 0.001;
  d = clean;
  ApplyDepthNoise(d, n, 3);
  for (float z : d.depth_m) ASSERT_NEAR(z * 1000, std::round(z * 1000), 1e-3);
}

// A box 0.5 m away in front of a wall 1.0 m away: the second imager, 50 mm to the right, cannot see
// the wall for f b (1/z_box - 1/z_wall) pixels left of the box, nor the first f b / z columns.
TEST(DepthNoiseTest, StereoShadowLiesLeftOfNearSurfacesAndAlongTheLeftEdge) {
  DepthImage d = Flat(1.0, 400, 300);
  const int w = 400;
  for (int v = 0; v < 300; ++v)
    for (int u = 200; u < 260; ++u) d.depth_m[v * w + u] = 0.5f;
  const double fb = d.intrinsics.fx * 0.05;
  const auto shadow = StereoShadow(d, 0.05, 0.02);
  const int row = 150;
  int band = 0, left_edge = 0, elsewhere = 0;
  for (int u = 0; u < w; ++u) {
    const bool s = shadow[row * w + u];
    if (u < 200 && u >= 200 - fb * (1 / 0.5 - 1 / 1.0) - 1) band += s;
    else if (u < fb / 1.0 + 1) left_edge += s;
    else elsewhere += s;
  }
  EXPECT_NEAR(band, fb * (1 / 0.5 - 1 / 1.0), 1.0);
  EXPECT_NEAR(left_edge, fb / 1.0, 1.0);
  EXPECT_EQ(elsewhere, 0);  // not right of the box, not on the box, not on the open wall
}

// Within veil_px of a depth edge a pixel is invalid with one probability, flies to a depth
// between the surfaces with another, else keeps its surface; away from edges none of this.
TEST(DepthNoiseTest, VeilPixelsFlyOrVanishInTheConfiguredShares) {
  DepthNoiseConfig n = NoiseOnly();
  n.veil_px = 2;
  n.subpixel_px = 0;
  const int w = 400, h = 300;
  DepthImage d = Flat(1.0, w, h);
  for (int v = 0; v < h; ++v)
    for (int u = w / 2; u < w; ++u) d.depth_m[v * w + u] = 0.8f;  // a 0.2 m step
  const DepthImage clean = d;
  ApplyDepthNoise(d, n, 9);
  int veil = 0, invalid = 0, flying = 0, changed_elsewhere = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = d.depth_m[v * w + u], z0 = clean.depth_m[v * w + u];
      if (std::abs(u - (w / 2 - 0.5)) < n.veil_px + 0.5) {
        ++veil;
        invalid += std::isnan(z);
        flying += z > 0.8f + 1e-4f && z < 1.0f - 1e-4f;
      } else {
        changed_elsewhere += !(std::fabs(z - z0) < 1e-6f);
      }
    }
  const double sd = std::sqrt(0.25 / veil);  // binomial, at worst
  EXPECT_NEAR(double(invalid) / veil, n.edge_invalid_fraction, 4 * sd);
  // A flying pixel is drawn uniformly between the surfaces, so almost none lands on one.
  EXPECT_NEAR(double(flying) / veil, n.flying_pixel_fraction, 4 * sd);
  EXPECT_EQ(changed_elsewhere, 0);
}

// Holes ramp from none at grazing_start_deg to all at grazing_end_deg (a tilted plane spans
// angles up to nearly 90 deg across this 73 deg wide image).
TEST(DepthNoiseTest, GrazingSurfacesHaveHolesAsTheRampSays) {
  DepthNoiseConfig n = NoiseOnly();
  n.grazing_start_deg = 70;
  n.grazing_end_deg = 85;
  EXPECT_DOUBLE_EQ(GrazingHoleProbability(60 * M_PI / 180, n), 0);
  EXPECT_NEAR(GrazingHoleProbability(80 * M_PI / 180, n), 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(GrazingHoleProbability(88 * M_PI / 180, n), 1);
  for (double tilt_deg : {50.0, 77.0}) {
    const double tilt = tilt_deg * M_PI / 180;
    DepthImage d = TiltedPlane(0.8, tilt, 200, 150);
    const auto angles = IncidenceAngles(d, n.edge_jump_m);
    ApplyDepthNoise(d, n, 13);
    double expected = 0;
    int holes = 0, count = 0;
    for (size_t i = 0; i < d.depth_m.size(); ++i) {
      if (!std::isfinite(angles[i])) continue;
      expected += GrazingHoleProbability(angles[i], n);
      holes += std::isnan(d.depth_m[i]);
      ++count;
    }
    EXPECT_NEAR(holes, expected, 4 * std::sqrt(0.25 * count) + 1) << tilt_deg << " deg";
  }
}

// Material holes follow their equations: a matte default surface keeps full signal over the whole
// range, a dark one loses pixels by the signal ramp, a glossy one glares within its lobe.
TEST(DepthNoiseTest, MaterialHoleProbabilityFollowsSignalAndGlare) {
  const DepthNoiseConfig n;
  const SurfaceOptics matte;
  for (double z = 0.2; z <= n.max_range_m; z += 0.1)
    for (double th_deg : {0.0, 30.0, 60.0, 89.0})
      EXPECT_EQ(MaterialHoleProbability(z, th_deg * M_PI / 180, matte.albedo, matte.specular, n), 0) << z;
  // Dark: signal = albedo (reference / z)^2; halfway between the two levels is p = 1/2.
  const double albedo = 0.08, mid = 0.5 * (n.dark_signal_full + n.dark_signal_none);
  const double z_mid = n.signal_reference_m * std::sqrt(albedo / mid);
  EXPECT_NEAR(MaterialHoleProbability(z_mid, 0.5, albedo, 0, n), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(MaterialHoleProbability(z_mid * 2, 0.5, albedo, 0, n), 1);
  EXPECT_DOUBLE_EQ(MaterialHoleProbability(z_mid / 2, 0.5, albedo, 0, n), 0);
  // Glare: specular head-on, specular e^-1/2 one lobe width off, while the diffuse part is bright.
  const double lobe = n.specular_lobe_deg * M_PI / 180;
  EXPECT_NEAR(MaterialHoleProbability(0.4, 0, 0.6, 0.7, n), 0.7, 1e-12);
  EXPECT_NEAR(MaterialHoleProbability(0.4, lobe, 0.6, 0.7, n), 0.7 * std::exp(-0.5), 1e-12);
}

// On an image, a dark patch loses the share of pixels its probability says; matte surfaces and no
// surface map give the same image bit for bit.
TEST(DepthNoiseTest, DarkSurfacesHaveHolesAndMatteOnesAreUnchanged) {
  DepthNoiseConfig n = NoiseOnly();
  const double albedo = 0.08, mid = 0.5 * (n.dark_signal_full + n.dark_signal_none);
  const DepthImage clean = Flat(n.signal_reference_m * std::sqrt(albedo / mid));
  const size_t pixels = clean.depth_m.size();
  DepthImage plain = clean, matte = clean, dark = clean;
  ApplyDepthNoise(plain, n, 21);
  ApplyDepthNoise(matte, n, 21, SurfaceMap{std::vector<float>(pixels, 0.6f), std::vector<float>(pixels, 0.0f)});
  EXPECT_EQ(0, std::memcmp(plain.depth_m.data(), matte.depth_m.data(), pixels * sizeof(float)));
  SurfaceMap patch{std::vector<float>(pixels, 0.6f), std::vector<float>(pixels, 0.0f)};
  for (size_t i = 0; i < pixels / 2; ++i) patch.albedo[i] = static_cast<float>(albedo);  // the top half
  ApplyDepthNoise(dark, n, 21, patch);
  size_t holes_top = 0, holes_bottom = 0;
  for (size_t i = 0; i < pixels; ++i) (i < pixels / 2 ? holes_top : holes_bottom) += std::isnan(dark.depth_m[i]);
  const double half = pixels / 2.0;
  EXPECT_NEAR(holes_top, 0.5 * half, 4 * std::sqrt(0.25 * half));  // p = 1/2, independent draws
  EXPECT_EQ(holes_bottom, 0u);
}

// The angles come from the image itself: a tilted plane's pixels see it at the true angle.
TEST(DepthNoiseTest, IncidenceAnglesMatchATiltedPlanesGeometry) {
  const double tilt = 40 * M_PI / 180;
  const DepthImage d = TiltedPlane(0.8, tilt, 200, 150);
  const auto angles = IncidenceAngles(d, 0.02);
  const Eigen::Vector3d normal(std::sin(tilt), 0, -std::cos(tilt));
  const CameraIntrinsics& K = d.intrinsics;
  for (int v = 0; v < K.height; v += 7)
    for (int u = 0; u < K.width; u += 7) {
      const Eigen::Vector3d ray((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1);
      const double truth = std::acos(std::fabs(normal.dot(ray.normalized())));
      const float angle = angles[v * K.width + u];
      // Beyond about 70 deg neighbouring depths differ by more than the edge jump: no angle.
      if (truth > 70 * M_PI / 180 && std::isnan(angle)) continue;
      ASSERT_NEAR(angle, truth, 1e-3) << u << ", " << v;  // float depths
    }
}

TEST(DepthNoiseTest, SimpleModelHasTheStereoRmsOfItsDistance) {
  DepthNoiseConfig n = Simple();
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

TEST(DepthNoiseTest, SimpleModelMakesEdgesAndOutOfRangeInvalid) {
  DepthNoiseConfig n = Simple();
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

// The ziggurat's draws are standard normal: mean, variance and kurtosis, and the shares beyond 1,
// 2 and 3 sigma and beyond the tail's start (R = 3.44, drawn by its own method) as the normal CDF
// gives them. Tolerances: 5 standard errors of each estimate for N draws.
TEST(DepthNoiseTest, ZigguratDrawsAreStandardNormal) {
  constexpr int kDraws = 4000000;
  SplitMix64 rng{2024};
  double sum = 0, sum2 = 0, sum4 = 0;
  std::array<int, 4> beyond{};
  const std::array<double, 4> at = {1.0, 2.0, 3.0, 3.442619855899};
  for (int i = 0; i < kDraws; ++i) {
    const double z = ZigguratNormal(rng);
    sum += z, sum2 += z * z, sum4 += z * z * z * z;
    for (size_t k = 0; k < at.size(); ++k) beyond[k] += std::fabs(z) > at[k];
  }
  const double n = kDraws;
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96 / n));  // var(z^4) = 105 - 9
  for (size_t k = 0; k < at.size(); ++k) {
    const double p = std::erfc(at[k] / std::sqrt(2.0));
    EXPECT_NEAR(beyond[k] / n, p, 5 * std::sqrt(p * (1 - p) / n)) << "beyond " << at[k];
  }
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
