#include "sim/depth_noise.h"

#include <cmath>
#include <limits>
#include <random>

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

void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed) {
  if (!n.enabled) return;
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const std::vector<float> clean = image.depth_m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::mt19937_64 rng(seed);
  auto at = [&](int u, int v) { return clean[static_cast<size_t>(v) * w + u]; };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      float& out = image.depth_m[static_cast<size_t>(v) * w + u];
      const float z = at(u, v);
      // Draw every pixel's randomness so the pattern does not shift with the scene content.
      const uint64_t r1 = rng(), r2 = rng(), r3 = rng();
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
      if (edge || UnitFromBits(r3) < n.dropout_fraction) { out = nan; continue; }
      const double sigma = StereoDepthSigma(z, image.intrinsics.fx, n);
      out = static_cast<float>(z + sigma * StandardNormal(r1, r2));
    }
  }
}

}  // namespace restock
