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

// The generator of one row of one kind of draw.
SplitMix64 RowStream(uint64_t seed, int row, uint64_t kind) {
  SplitMix64 mix{seed ^ (0x632be59bd9b4e019ull * (kind + 1))};
  return {mix() ^ (0xd1b54a32d192ed03ull * static_cast<uint64_t>(row + 1))};
}

// Ziggurat tables (Doornik 2005, ZIGNOR): x[i] the layers' right edges, ratio[i] = x[i+1] / x[i].
struct ZigguratTables {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;           // where the tail starts
  static constexpr double kV = 9.91256303526217e-3;       // each layer's area
  double x[kLayers + 1], ratio[kLayers];
  ZigguratTables() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;  // the bottom layer holds the tail: as wide as its area over f(R)
    x[1] = kR;
    x[kLayers] = 0;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};
const ZigguratTables kZiggurat;

// `count` standard normals from one stream.
void FillNormals(SplitMix64& rng, float* out, int count) {
  for (int i = 0; i < count; ++i) out[i] = static_cast<float>(ZigguratNormal(rng));
}

// Floor and round without the C library: x86-64's baseline has no rounding instruction, and the
// library calls were a tenth of the stereo model's time.
inline int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
// Round to nearest (ties to even) for |x| < 2^51: adding 1.5 * 2^52 leaves no fraction bits.
inline double RoundNearest(double x) {
  constexpr double kShift = 0x1.8p52;  // without -ffast-math the two adds are not folded away
  return (x + kShift) - kShift;
}
inline double Square(double x) { return x * x; }

// acos on [0, 1] within 2e-8 rad (Abramowitz and Stegun 4.4.46), without the C library's call.
inline double AcosUnit(double x) {
  const double p = ((((((-0.0012624911 * x + 0.0066700901) * x - 0.0170881256) * x + 0.0308918810) * x -
                       0.0501743046) * x + 0.0889789874) * x - 0.2145988016) * x + 1.5707963050;
  return std::sqrt(std::max(0.0, 1 - x)) * p;
}

// White Gaussian noise blurred by a Gaussian of std `sigma_px` and rescaled to unit variance: its
// autocorrelation at a lag of k pixels is exp(-k^2 / (4 sigma^2)). The field is drawn on a padded
// grid so that it is stationary up to the image border. Each pass runs along rows so that it
// vectorises; the taps are summed in the same order whatever the thread count.
void CorrelatedField(int w, int h, double sigma_px, uint64_t seed, std::vector<float>& white, std::vector<float>& out) {
  const int r = sigma_px > 0 ? static_cast<int>(std::ceil(3 * sigma_px)) : 0;
  const int pw = w + 2 * r, ph = h + 2 * r;
  std::vector<float>& padded = r == 0 ? out : white;
  padded.resize(static_cast<size_t>(pw) * ph);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < ph; ++v) {
    SplitMix64 rng = RowStream(seed, v, 2);
    FillNormals(rng, &padded[static_cast<size_t>(v) * pw], pw);
  }
  if (r == 0) return;
  std::vector<float> g(2 * r + 1);
  double sum = 0, sum2 = 0;
  std::vector<double> gd(2 * r + 1);
  for (int k = -r; k <= r; ++k) sum += gd[k + r] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  for (double& x : gd) {
    x /= sum;
    sum2 += x * x;
  }
  const float unit = static_cast<float>(1.0 / sum2);  // a separable blur leaves variance (sum g^2)^2
  for (int k = 0; k <= 2 * r; ++k) g[k] = static_cast<float>(gd[k]);
  out.resize(static_cast<size_t>(w) * h);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    std::vector<float> across(pw, 0.0f);  // vertical pass: padded rows v .. v + 2r into image row v
    for (int k = 0; k <= 2 * r; ++k) {
      const float* in = &white[static_cast<size_t>(v + k) * pw];
      const float gk = g[k];
      for (int u = 0; u < pw; ++u) across[u] += gk * in[u];
    }
    float* row = &out[static_cast<size_t>(v) * w];
    std::fill(row, row + w, 0.0f);
    for (int k = 0; k <= 2 * r; ++k) {
      const float gk = g[k];
      const float* in = &across[k];
      for (int u = 0; u < w; ++u) row[u] += gk * in[u];
    }
    for (int u = 0; u < w; ++u) row[u] *= unit;
  }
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

// Smallest and largest finite depth within `reach` pixels along row v and along each column, for
// every pixel of the row: `low` and `high` are the frame with NaN as +inf and -inf, so that the
// windows reduce with plain min and max and vectorise.
void CrossRanges(const std::vector<float>& low, const std::vector<float>& high, int w, int h, int v, int reach,
                 float* lo, float* hi) {
  const int v0 = std::max(0, v - reach), v1 = std::min(h - 1, v + reach);
  const float* row_lo = &low[static_cast<size_t>(v) * w];
  const float* row_hi = &high[static_cast<size_t>(v) * w];
  for (int u = 0; u < w; ++u) lo[u] = row_lo[u], hi[u] = row_hi[u];
  for (int vv = v0; vv <= v1; ++vv) {
    const float* a = &low[static_cast<size_t>(vv) * w];
    const float* b = &high[static_cast<size_t>(vv) * w];
    for (int u = 0; u < w; ++u) lo[u] = std::min(lo[u], a[u]), hi[u] = std::max(hi[u], b[u]);
  }
  for (int k = 1; k <= reach; ++k)
    for (int u = 0; u < w; ++u) {
      const int left = std::max(0, u - k), right = std::min(w - 1, u + k);
      lo[u] = std::min(lo[u], std::min(row_lo[left], row_lo[right]));
      hi[u] = std::max(hi[u], std::max(row_hi[left], row_hi[right]));
    }
}

// MaterialHoleProbability's glare term is the only costly one; it is zero on matte surfaces.
inline double MaterialHole(double z, double theta, double albedo, double specular, const DepthNoiseConfig& n) {
  if (specular == 0 && albedo * n.signal_reference_m * n.signal_reference_m >= n.dark_signal_none * z * z) return 0;
  return MaterialHoleProbability(z, theta, albedo, specular, n);
}

// The frame-sized inputs of the stereo model, filled from the clean frame.
struct StereoBuffers {
  std::vector<float>& clean;
  std::vector<float>& low;   // the clean frame, NaN as +inf
  std::vector<float>& high;  // and as -inf
  std::vector<float>& theta;
  std::vector<uint8_t>& shadow;
  std::vector<float>& white;
  std::vector<float>& correlated;
};

void IncidenceAnglesInto(const DepthImage& image, double edge_jump_m, std::vector<float>& theta);
void StereoShadowInto(const DepthImage& image, double baseline_m, double edge_jump_m, std::vector<uint8_t>& shadow);

void ApplyStereoNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed, const SurfaceMap& surfaces,
                      StereoBuffers b) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const double fb = image.intrinsics.fx * n.baseline_m;
  b.clean.assign(image.depth_m.begin(), image.depth_m.end());
  IncidenceAnglesInto(image, n.edge_jump_m, b.theta);
  if (n.stereo_shadow) StereoShadowInto(image, n.baseline_m, n.edge_jump_m, b.shadow);
  else b.shadow.clear();
  CorrelatedField(w, h, n.correlation_px, seed, b.white, b.correlated);
  const std::vector<float>& clean = b.clean;
  const std::vector<float>& theta = b.theta;
  const std::vector<uint8_t>& shadow = b.shadow;
  const std::vector<float>& correlated = b.correlated;
  const double share_c = std::sqrt(n.correlated_fraction), share_w = std::sqrt(1 - n.correlated_fraction);
  const size_t pixels = static_cast<size_t>(w) * h;
  const bool materials = n.material_holes && surfaces.albedo.size() == pixels && surfaces.specular.size() == pixels;
  const bool veils = n.veil_px > 0 && n.edge_jump_m > 0;
  if (veils) {
    b.low.resize(pixels);
    b.high.resize(pixels);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < pixels; ++i) {
      const bool finite = std::fabs(clean[i]) <= std::numeric_limits<float>::max();  // vectorises; isfinite does not
      b.low[i] = finite ? clean[i] : kInf;
      b.high[i] = finite ? clean[i] : -kInf;
    }
  }
  const double step = n.disparity_step_px, unit = n.depth_unit_m;
  const double per_step = step > 0 ? 1 / step : 0, per_unit = unit > 0 ? 1 / unit : 0;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    SplitMix64 draws = RowStream(seed, v, 1), normals = RowStream(seed, v, 3);
    std::vector<float> white(w), lo(veils ? w : 0), hi(veils ? w : 0);
    FillNormals(normals, white.data(), w);
    if (veils) CrossRanges(b.low, b.high, w, h, v, n.veil_px, lo.data(), hi.data());
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      // Every pixel draws the same numbers whatever it sees, so the pattern never shifts: two
      // words, each two 32-bit uniforms.
      const uint64_t word_a = draws(), word_b = draws();
      constexpr double k32 = 0x1.0p-32;
      const double drop = (word_a >> 32) * k32, veil = (word_a & 0xffffffffu) * k32, mix = (word_b >> 32) * k32,
                   hole = (word_b & 0xffffffffu) * k32;
      float& out = image.depth_m[i];
      double z = clean[i];
      if (!std::isfinite(z) || z < n.min_range_m || z > n.max_range_m) { out = kNaN; continue; }
      if ((!shadow.empty() && shadow[i]) || drop < n.dropout_fraction) { out = kNaN; continue; }
      // Veil: a matching window across a depth edge mixes both surfaces, or finds no match.
      if (veils && hi[u] - lo[u] > n.edge_jump_m) {
        if (veil < n.edge_invalid_fraction) { out = kNaN; continue; }
        if (veil < n.edge_invalid_fraction + n.flying_pixel_fraction) z = lo[u] + mix * (hi[u] - lo[u]);
      }
      const double th = std::isfinite(theta[i]) ? theta[i] : 0.0;
      double p_hole = GrazingHoleProbability(th, n);
      // Independent causes share the one draw; a matte pixel keeps exactly the grazing term.
      if (materials) {
        const double p_material = MaterialHole(z, th, surfaces.albedo[i], surfaces.specular[i], n);
        if (p_material > 0) p_hole = 1 - (1 - p_hole) * (1 - p_material);
      }
      if (hole < p_hole) { out = kNaN; continue; }
      double d = fb / z + DisparitySigma(th, n) * (share_c * correlated[i] + share_w * white[u]);
      if (step > 0) d = step * RoundNearest(d * per_step);
      if (!(d > 0)) { out = kNaN; continue; }
      z = fb / d;
      if (unit > 0) z = unit * RoundNearest(z * per_unit);
      out = static_cast<float>(z);
    }
  }
}

}  // namespace

double ZigguratNormal(SplitMix64& rng) {
  const ZigguratTables& t = kZiggurat;
  for (;;) {
    const uint64_t word = rng();
    const double u = 2 * UnitFromBits(word) - 1;  // the top 53 bits
    const int i = static_cast<int>(word & 0x7f);   // the low 7, not among them
    if (std::fabs(u) < t.ratio[i]) return u * t.x[i];  // inside the layer's rectangle: ~99%
    if (i == 0) {  // the bottom layer's overhang is the tail beyond R (Marsaglia 1964)
      double x, y;
      do {
        x = std::log(1.0 - UnitFromBits(rng())) / ZigguratTables::kR;
        y = std::log(1.0 - UnitFromBits(rng()));
      } while (-2 * y < x * x);
      return u < 0 ? x - ZigguratTables::kR : ZigguratTables::kR - x;
    }
    // In the wedge between the rectangle and the density: accept under the curve.
    const double x = u * t.x[i];
    const double f0 = std::exp(-0.5 * (t.x[i] * t.x[i] - x * x)), f1 = std::exp(-0.5 * (t.x[i + 1] * t.x[i + 1] - x * x));
    if (f1 + UnitFromBits(rng()) * (f0 - f1) < 1.0) return x;
  }
}

std::vector<float> IncidenceAngles(const DepthImage& image, double edge_jump_m) {
  std::vector<float> theta;
  IncidenceAnglesInto(image, edge_jump_m, theta);
  return theta;
}

std::vector<uint8_t> StereoShadow(const DepthImage& image, double baseline_m, double edge_jump_m) {
  std::vector<uint8_t> shadow;
  StereoShadowInto(image, baseline_m, edge_jump_m, shadow);
  return shadow;
}

namespace {

void IncidenceAnglesInto(const DepthImage& image, double edge_jump_m, std::vector<float>& theta) {
  const CameraIntrinsics& K = image.intrinsics;
  const int w = K.width, h = K.height;
  theta.resize(static_cast<size_t>(w) * h);
  std::vector<float> ray_x(w);
  for (int u = 0; u < w; ++u) ray_x[u] = static_cast<float>((u + 0.5 - K.cx) / K.fx);
  const float jump = static_cast<float>(edge_jump_m);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    float* out = &theta[static_cast<size_t>(v) * w];
    std::fill(out, out + w, kNaN);
    const float* row = &image.depth_m[static_cast<size_t>(v) * w];
    const float* up = v > 0 ? row - w : nullptr;
    const float* down = v + 1 < h ? row + w : nullptr;
    const float ray_y = static_cast<float>((v + 0.5 - K.cy) / K.fy), pixel_y = static_cast<float>(1 / K.fy);
    for (int u = 0; u < w; ++u) {
      const float z = row[u];
      if (!(std::fabs(z) <= std::numeric_limits<float>::max())) continue;
      // A neighbour on the same surface: central differences where both are, one-sided where one is.
      auto same = [&](float zn) { return std::fabs(zn - z) <= jump; };  // false for NaN and inf
      const bool right = u + 1 < w && same(row[u + 1]), left = u > 0 && same(row[u - 1]);
      const bool below = down && same(down[u]), above = up && same(up[u]);
      if (!(right || left) || !(below || above)) continue;
      // Tangents along the row and the column (camera frame) from the neighbours' points.
      const float zr = right ? row[u + 1] : z, zl = left ? row[u - 1] : z;
      const float xr = right ? ray_x[u + 1] : ray_x[u], xl = left ? ray_x[u - 1] : ray_x[u];
      const float tu_x = xr * zr - xl * zl, tu_y = ray_y * (zr - zl), tu_z = zr - zl;
      const float zd = below ? down[u] : z, za = above ? up[u] : z;
      const float yd = below ? ray_y + pixel_y : ray_y, ya = above ? ray_y - pixel_y : ray_y;
      const float tv_x = ray_x[u] * (zd - za), tv_y = yd * zd - ya * za, tv_z = zd - za;
      const float nx = tu_y * tv_z - tu_z * tv_y, ny = tu_z * tv_x - tu_x * tv_z, nz = tu_x * tv_y - tu_y * tv_x;
      // The line of sight is (ray_x, ray_y, 1) times z; the angle does not depend on z.
      const float rx = ray_x[u], ry = ray_y;
      const float norms2 = (nx * nx + ny * ny + nz * nz) * (rx * rx + ry * ry + 1);
      if (!(norms2 > 0)) continue;
      const float c = std::fabs(nx * rx + ny * ry + nz) / std::sqrt(norms2);
      out[u] = static_cast<float>(AcosUnit(std::min(1.0f, c)));
    }
  }
}

void StereoShadowInto(const DepthImage& image, double baseline_m, double edge_jump_m, std::vector<uint8_t>& shadow) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  const double fb = image.intrinsics.fx * baseline_m;
  shadow.assign(static_cast<size_t>(w) * h, 0);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < h; ++v) {
    // What the second imager sees on this row: the largest disparity landing in each column,
    // surfaces splatted between neighbouring pixels so that they have no gaps.
    std::vector<double> nearest(w, -1), disparity(w, -1);
    const float* z = &image.depth_m[static_cast<size_t>(v) * w];
    for (int u = 0; u < w; ++u)  // comparisons, not isfinite, so that the loop vectorises (NaN fails them)
      disparity[u] = z[u] > 0 && z[u] <= std::numeric_limits<float>::max() ? fb / z[u] : -1.0;
    auto splat = [&](double x0, double x1, double d) {
      const int a = std::max(FloorInt(std::min(x0, x1)), 0), b = std::min(FloorInt(std::max(x0, x1)), w - 1);
      for (int c = a; c <= b; ++c) nearest[c] = std::max(nearest[c], d);
    };
    for (int u = 0; u < w; ++u) {
      const double d = disparity[u];
      if (d < 0) continue;
      const double x = u + 0.5 - d;
      splat(x, x, d);
      if (u + 1 < w && disparity[u + 1] > 0 && std::fabs(z[u + 1] - z[u]) <= edge_jump_m)
        splat(x, u + 1.5 - disparity[u + 1], std::min(d, disparity[u + 1]));
    }
    for (int u = 0; u < w; ++u) {
      const double d = disparity[u];
      if (d < 0) continue;
      const double x = u + 0.5 - d;
      // Only a surface nearer by more than an edge jump hides this one: none shadows itself.
      const double tolerance = fb / std::max(1e-6, z[u] - edge_jump_m) - d;
      shadow[static_cast<size_t>(v) * w + u] = x < 0 || nearest[FloorInt(x)] > d + tolerance;
    }
  }
}

}  // namespace

double MaterialHoleProbability(double z_m, double theta_rad, double albedo, double specular,
                               const DepthNoiseConfig& n) {
  const double signal = albedo * (1 - specular) * Square(n.signal_reference_m / std::max(z_m, 1e-6));
  const double span = n.dark_signal_none - n.dark_signal_full;
  const double p_dark = signal <= n.dark_signal_full ? 1.0
                        : signal >= n.dark_signal_none ? 0.0
                                                       : (n.dark_signal_none - signal) / span;
  const double lobe = n.specular_lobe_deg * M_PI / 180;
  const double p_glare = specular * std::exp(-theta_rad * theta_rad / (2 * lobe * lobe));
  return 1 - (1 - p_dark) * (1 - p_glare);
}

void DepthCameraModel::Apply(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed, const SurfaceMap& surfaces) {
  if (!n.enabled) return;
  if (n.model == DepthNoiseModel::kSimple) return ApplySimpleNoise(image, n, seed);
  ApplyStereoNoise(image, n, seed, surfaces, {clean_, low_, high_, theta_, shadow_, white_, field_});
}

void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& n, uint64_t seed, const SurfaceMap& surfaces) {
  DepthCameraModel().Apply(image, n, seed, surfaces);
}

}  // namespace restock
