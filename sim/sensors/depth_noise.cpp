#include "sim/sensors/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/mesh.h"

namespace restock {

double StereoDepthSigma(double z, double focal_px, const DepthNoiseConfig& n) {
  return z * z * n.subpixel_px / (focal_px * n.baseline_m);
}

double DisparitySigma(double theta, const DepthNoiseConfig& n) {
  const double t = std::clamp(theta, 0.0, 89.0 * M_PI / 180);  // the term diverges at 90 deg
  return n.subpixel_px * (1 + n.angle_gain * t * t / ((M_PI / 2 - t) * (M_PI / 2 - t)));
}

double GrazingHoleProbability(double theta, const DepthNoiseConfig& n) {
  const double start = n.grazing_start_deg * M_PI / 180, end = n.grazing_end_deg * M_PI / 180;
  if (!(theta > start)) return 0;
  return end > start ? std::min(1.0, (theta - start) / (end - start)) : 1.0;
}

double StandardNormal(uint64_t a, uint64_t b) {
  const double u1 = 1.0 - UnitFromBits(a);  // (0, 1]: log stays finite
  const double u2 = UnitFromBits(b);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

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

// The generator of one row of one kind of draw.
SplitMix64 RowStream(uint64_t seed, int row, uint64_t kind) {
  SplitMix64 mix{seed ^ (0x632be59bd9b4e019ull * (kind + 1))};
  return {mix() ^ (0xd1b54a32d192ed03ull * static_cast<uint64_t>(row + 1))};
}

// `count` standard normals from one stream (Box-Muller pairs).
void FillNormals(SplitMix64& rng, float* out, int count) {
  for (int i = 0; i < count; i += 2) {
    const double r = std::sqrt(-2.0 * std::log(1.0 - UnitFromBits(rng())));
    const double a = 2.0 * M_PI * UnitFromBits(rng());
    out[i] = static_cast<float>(r * std::cos(a));
    if (i + 1 < count) out[i + 1] = static_cast<float>(r * std::sin(a));
  }
}

// White Gaussian noise blurred by a Gaussian of std `sigma_px` and rescaled to unit variance: its
// autocorrelation at a lag of k pixels is exp(-k^2 / (4 sigma^2)). The field is drawn on a padded
// grid so that it is stationary up to the image border.
std::vector<float> CorrelatedField(int w, int h, double sigma_px, uint64_t seed) {
  const int r = sigma_px > 0 ? static_cast<int>(std::ceil(3 * sigma_px)) : 0;
  const int pw = w + 2 * r, ph = h + 2 * r;
  std::vector<float> white(static_cast<size_t>(pw) * ph);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < ph; ++v) {
    SplitMix64 rng = RowStream(seed, v, 2);
    FillNormals(rng, &white[static_cast<size_t>(v) * pw], pw);
  }
  if (r == 0) return white;
  std::vector<double> g(2 * r + 1);
  double sum = 0, sum2 = 0;
  for (int k = -r; k <= r; ++k) sum += g[k + r] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  for (double& x : g) {
    x /= sum;
    sum2 += x * x;
  }
  const double unit = 1.0 / sum2;  // a separable blur leaves variance (sum g^2)^2: scale its std back
  std::vector<float> across(static_cast<size_t>(pw) * h), out(static_cast<size_t>(w) * h);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v)  // vertical pass: padded rows v .. v + 2r into image row v
    for (int u = 0; u < pw; ++u) {
      double acc = 0;
      for (int k = 0; k <= 2 * r; ++k) acc += g[k] * white[static_cast<size_t>(v + k) * pw + u];
      across[static_cast<size_t>(v) * pw + u] = static_cast<float>(acc);
    }
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double acc = 0;
      for (int k = 0; k <= 2 * r; ++k) acc += g[k] * across[static_cast<size_t>(v) * pw + u + k];
      out[static_cast<size_t>(v) * w + u] = static_cast<float>(acc * unit);
    }
  return out;
}

// The first depth model (`simple`): white axial noise, every depth edge invalid, random dropouts.
void ApplySimpleNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const std::vector<float> clean = image.depth_m;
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
      if (!std::isfinite(z) || z < n.min_range_m || z > n.max_range_m) { out = kNaN; continue; }
      bool edge = false;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4 && n.edge_jump_m > 0 && !edge; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const float zn = at(uu, vv);
        edge = !std::isfinite(zn) || std::fabs(zn - z) > n.edge_jump_m;
      }
      if (edge || UnitFromBits(drop) < n.dropout_fraction) { out = kNaN; continue; }
      out = static_cast<float>(z + StereoDepthSigma(z, fx, n) * normal);
    }
  }
}

// Smallest and largest finite depth within `reach` pixels along the row and the column.
std::pair<float, float> CrossRange(const std::vector<float>& z, int w, int h, int u, int v, int reach) {
  float lo = z[static_cast<size_t>(v) * w + u], hi = lo;
  for (int k = -reach; k <= reach; ++k) {
    for (auto [uu, vv] : {std::pair<int, int>{u + k, v}, {u, v + k}}) {
      if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
      const float x = z[static_cast<size_t>(vv) * w + uu];
      if (!std::isfinite(x)) continue;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return {lo, hi};
}

void ApplyStereoNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed, const SurfaceMap& surfaces) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const double fb = image.intrinsics.fx * n.baseline_m;
  const std::vector<float> clean = image.depth_m;
  const std::vector<float> theta = IncidenceAngles(image, n.edge_jump_m);
  const std::vector<uint8_t> shadow = n.stereo_shadow ? StereoShadow(image, n.baseline_m, n.edge_jump_m) : std::vector<uint8_t>();
  const std::vector<float> correlated = CorrelatedField(w, h, n.correlation_px, seed);
  const double share_c = std::sqrt(n.correlated_fraction), share_w = std::sqrt(1 - n.correlated_fraction);
  const size_t pixels = static_cast<size_t>(w) * h;
  const bool materials = n.material_holes && surfaces.albedo.size() == pixels && surfaces.specular.size() == pixels;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    SplitMix64 draws = RowStream(seed, v, 1), normals = RowStream(seed, v, 3);
    std::vector<float> white(w);
    FillNormals(normals, white.data(), w);
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      // Every pixel draws the same numbers whatever it sees, so the pattern never shifts.
      const double drop = UnitFromBits(draws()), veil = UnitFromBits(draws()), mix = UnitFromBits(draws()),
                   hole = UnitFromBits(draws());
      float& out = image.depth_m[i];
      double z = clean[i];
      if (!std::isfinite(z) || z < n.min_range_m || z > n.max_range_m) { out = kNaN; continue; }
      if ((!shadow.empty() && shadow[i]) || drop < n.dropout_fraction) { out = kNaN; continue; }
      // Veil: a matching window across a depth edge mixes both surfaces, or finds no match.
      if (n.veil_px > 0 && n.edge_jump_m > 0) {
        const auto [lo, hi] = CrossRange(clean, w, h, u, v, n.veil_px);
        if (hi - lo > n.edge_jump_m) {
          if (veil < n.edge_invalid_fraction) { out = kNaN; continue; }
          if (veil < n.edge_invalid_fraction + n.flying_pixel_fraction) z = lo + mix * (hi - lo);
        }
      }
      const double th = std::isfinite(theta[i]) ? theta[i] : 0.0;
      double p_hole = GrazingHoleProbability(th, n);
      // Independent causes share the one draw; a matte pixel keeps exactly the grazing term.
      if (materials) {
        const double p_material = MaterialHoleProbability(z, th, surfaces.albedo[i], surfaces.specular[i], n);
        if (p_material > 0) p_hole = 1 - (1 - p_hole) * (1 - p_material);
      }
      if (hole < p_hole) { out = kNaN; continue; }
      double d = fb / z + DisparitySigma(th, n) * (share_c * correlated[i] + share_w * white[u]);
      if (n.disparity_step_px > 0) d = n.disparity_step_px * std::round(d / n.disparity_step_px);
      if (!(d > 0)) { out = kNaN; continue; }
      z = fb / d;
      if (n.depth_unit_m > 0) z = n.depth_unit_m * std::round(z / n.depth_unit_m);
      out = static_cast<float>(z);
    }
  }
}

}  // namespace

std::vector<float> IncidenceAngles(const DepthImage& image, double edge_jump_m) {
  const CameraIntrinsics& K = image.intrinsics;
  const int w = K.width, h = K.height;
  std::vector<float> theta(static_cast<size_t>(w) * h, kNaN);
  auto point = [&](int u, int v) {
    const double z = image.at(u, v);
    return Eigen::Vector3d((u + 0.5 - K.cx) / K.fx * z, (v + 0.5 - K.cy) / K.fy * z, z);
  };
  // A neighbour on the same surface as (u, v), or none.
  auto same = [&](int u, int v, int uu, int vv) {
    if (uu < 0 || vv < 0 || uu >= w || vv >= h) return false;
    const float zn = image.at(uu, vv);
    return std::isfinite(zn) && std::fabs(zn - image.at(u, v)) <= edge_jump_m;
  };
  // Central difference where both neighbours lie on the surface, one-sided where one does.
  auto tangent = [&](int u, int v, int du, int dv, Eigen::Vector3d& t) {
    const bool fwd = same(u, v, u + du, v + dv), back = same(u, v, u - du, v - dv);
    if (fwd && back) t = point(u + du, v + dv) - point(u - du, v - dv);
    else if (fwd) t = point(u + du, v + dv) - point(u, v);
    else if (back) t = point(u, v) - point(u - du, v - dv);
    return fwd || back;
  };
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!std::isfinite(image.at(u, v))) continue;
      Eigen::Vector3d tu, tv;
      if (!tangent(u, v, 1, 0, tu) || !tangent(u, v, 0, 1, tv)) continue;
      const Eigen::Vector3d normal = tu.cross(tv), ray = point(u, v);
      const double norms = normal.norm() * ray.norm();
      if (norms <= 0) continue;
      theta[static_cast<size_t>(v) * w + u] =
          static_cast<float>(std::acos(std::min(1.0, std::fabs(normal.dot(ray)) / norms)));
    }
  return theta;
}

std::vector<uint8_t> StereoShadow(const DepthImage& image, double baseline_m, double edge_jump_m) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const double fb = image.intrinsics.fx * baseline_m;
  std::vector<uint8_t> shadow(static_cast<size_t>(w) * h, 0);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    // What the second imager sees on this row: the largest disparity landing in each column,
    // surfaces splatted between neighbouring pixels so that they have no gaps.
    std::vector<double> nearest(w, -1);
    auto splat = [&](double x0, double x1, double d) {
      const int a = static_cast<int>(std::floor(std::min(x0, x1))), b = static_cast<int>(std::floor(std::max(x0, x1)));
      for (int c = std::max(a, 0); c <= std::min(b, w - 1); ++c) nearest[c] = std::max(nearest[c], d);
    };
    const float* z = &image.depth_m[static_cast<size_t>(v) * w];
    for (int u = 0; u < w; ++u) {
      if (!std::isfinite(z[u]) || z[u] <= 0) continue;
      const double d = fb / z[u], x = u + 0.5 - d;
      splat(x, x, d);
      if (u + 1 < w && std::isfinite(z[u + 1]) && z[u + 1] > 0 && std::fabs(z[u + 1] - z[u]) <= edge_jump_m) {
        const double d1 = fb / z[u + 1];
        splat(x, u + 1.5 - d1, std::min(d, d1));
      }
    }
    for (int u = 0; u < w; ++u) {
      if (!std::isfinite(z[u]) || z[u] <= 0) continue;
      const double d = fb / z[u], x = u + 0.5 - d;
      // Only a surface nearer by more than an edge jump hides this one: none shadows itself.
      const double tolerance = fb / std::max(1e-6, z[u] - edge_jump_m) - d;
      shadow[static_cast<size_t>(v) * w + u] = x < 0 || nearest[static_cast<int>(std::floor(x))] > d + tolerance;
    }
  }
  return shadow;
}

double MaterialHoleProbability(double z_m, double theta_rad, double albedo, double specular,
                               const DepthNoiseConfig& n) {
  const double signal = albedo * (1 - specular) * std::pow(n.signal_reference_m / std::max(z_m, 1e-6), 2);
  const double span = n.dark_signal_none - n.dark_signal_full;
  const double p_dark = signal <= n.dark_signal_full ? 1.0
                        : signal >= n.dark_signal_none ? 0.0
                                                       : (n.dark_signal_none - signal) / span;
  const double lobe = n.specular_lobe_deg * M_PI / 180;
  const double p_glare = specular * std::exp(-theta_rad * theta_rad / (2 * lobe * lobe));
  return 1 - (1 - p_dark) * (1 - p_glare);
}

void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed, const SurfaceMap& surfaces) {
  if (!n.enabled) return;
  if (n.model == DepthNoiseModel::kSimple) return ApplySimpleNoise(image, n, seed);
  ApplyStereoNoise(image, n, seed, surfaces);
}

}  // namespace restock
