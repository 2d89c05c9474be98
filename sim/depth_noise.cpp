#include "sim/depth_noise.h"

#include <cmath>
#include <limits>

#include "core/geometry/mesh.h"

namespace restock {

double StereoDepthSigma(double z, double focal_px, const DepthNoiseConfig& n) {
  return z * z * n.subpixel_px / (focal_px * n.baseline_m);
}

double StandardNormal(uint64_t a, uint64_t b) {
  const double u1 = 1.0 - UnitFromBits(a);  // (0, 1]: log stays finite
  const double u2 = UnitFromBits(b);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace {

// SplitMix64: a tiny, fast generator; one stream per image row keeps the result independent of
// how rows are split across threads.
struct SplitMix64 {
  uint64_t state;
  uint64_t operator()() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

}  // namespace

void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed) {
  if (!n.enabled) return;
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const std::vector<float> clean = image.depth_m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto at = [&](int u, int v) { return clean[static_cast<size_t>(v) * w + u]; };
  const double fx = image.intrinsics.fx;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    SplitMix64 rng{seed ^ (0xd1b54a32d192ed03ull * static_cast<uint64_t>(v + 1))};
    double spare = 0;  // Box-Muller makes normals in pairs; the second serves the next pixel
    bool have_spare = false;
    for (int u = 0; u < w; ++u) {
      float& out = image.depth_m[static_cast<size_t>(v) * w + u];
      const float z = at(u, v);
      // Draw every pixel's randomness so the pattern does not shift with the scene content.
      const uint64_t drop = rng();
      double normal;
      if (have_spare) {
        normal = spare;
      } else {
        const double r = std::sqrt(-2.0 * std::log(1.0 - UnitFromBits(rng())));
        const double a = 2.0 * M_PI * UnitFromBits(rng());
        normal = r * std::cos(a);
        spare = r * std::sin(a);
      }
      have_spare = !have_spare;
      if (!std::isfinite(z) || z < n.min_range_m || z > n.max_range_m) { out = nan; continue; }
      // Depth edges: stereo matching fails where the surface jumps (veil and shadow points).
      bool edge = false;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4 && n.edge_jump_m > 0 && !edge; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const float zn = at(uu, vv);
        edge = !std::isfinite(zn) || std::fabs(zn - z) > n.edge_jump_m;
      }
      if (edge || UnitFromBits(drop) < n.dropout_fraction) { out = nan; continue; }
      out = static_cast<float>(z + StereoDepthSigma(z, fx, n) * normal);
    }
  }
}

}  // namespace restock
