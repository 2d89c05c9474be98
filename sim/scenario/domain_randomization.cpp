#include "sim/scenario/domain_randomization.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace restock {
namespace {

Range ReadRange(const Field& parent, const std::string& key, Range fallback, double lo, double hi) {
  if (!parent.Has(key)) return fallback;
  const Field f = parent[key];
  const auto v = f.AsDoubles(2);
  if (v[0] > v[1]) f.Fail("the range [" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + "] is inverted");
  CheckRange(f, v[0], lo, hi);
  CheckRange(f, v[1], lo, hi);
  return {v[0], v[1]};
}

// One stream per quantity: seed mixed with a per-quantity constant (splitmix64's increment).
std::mt19937_64 Stream(uint64_t seed, uint64_t quantity) { return std::mt19937_64(seed * 0x9e3779b97f4a7c15ull + quantity); }

double Draw(std::mt19937_64& rng, const Range& r) {
  return r.lo == r.hi ? r.lo : std::uniform_real_distribution<double>(r.lo, r.hi)(rng);
}

double Symmetric(std::mt19937_64& rng, double half) { return Draw(rng, {-half, half}); }

}  // namespace

bool RandomizationConfig::any() const {
  auto fixed = [](const Range& r, double v) { return r.lo == v && r.hi == v; };
  return !(fixed(mass_scale, 1) && fixed(friction_scale, 1) && com_offset_m == 0 && fixed(pad_friction, 0) &&
           fixed(depth_noise_scale, 1) && camera_translation_m == 0 && camera_rotation_deg == 0 &&
           fixed(lighting, 1) && initial_joint_offset_deg == 0 && stock_offset_m == 0);
}

RandomizationConfig ReadRandomization(const Field& f) {
  f.RequireKeysIn({"mass_scale", "friction_scale", "com_offset_m", "pad_friction", "depth_noise_scale",
                   "camera_translation_m", "camera_rotation_deg", "lighting", "initial_joint_offset_deg",
                   "stock_offset_m"});
  RandomizationConfig r;
  r.mass_scale = ReadRange(f, "mass_scale", r.mass_scale, 0.2, 5);
  r.friction_scale = ReadRange(f, "friction_scale", r.friction_scale, 0.2, 5);
  r.com_offset_m = GetInRange(f, "com_offset_m", r.com_offset_m, 0, 0.05);
  r.pad_friction = ReadRange(f, "pad_friction", r.pad_friction, 0, 3);
  if ((r.pad_friction.lo == 0) != (r.pad_friction.hi == 0))
    f["pad_friction"].Fail("is either [0, 0] (the model's) or a range of positive coefficients");
  r.depth_noise_scale = ReadRange(f, "depth_noise_scale", r.depth_noise_scale, 0, 10);
  r.camera_translation_m = GetInRange(f, "camera_translation_m", r.camera_translation_m, 0, 0.05);
  r.camera_rotation_deg = GetInRange(f, "camera_rotation_deg", r.camera_rotation_deg, 0, 5);
  r.lighting = ReadRange(f, "lighting", r.lighting, 0.1, 3);
  r.initial_joint_offset_deg = GetInRange(f, "initial_joint_offset_deg", r.initial_joint_offset_deg, 0, 20);
  r.stock_offset_m = GetInRange(f, "stock_offset_m", r.stock_offset_m, 0, 0.05);
  return r;
}

void ApplyRandomization(Scenario& s, const FixtureLayout& layout) {
  const RandomizationConfig& c = s.randomization;
  if (!c.any() || s.drawn.applied) return;
  RandomizationDraw& d = s.drawn;
  d.applied = true;
  // Per draw: a draw the reach check rejects (the stock leaving no row, say) is redrawn whole.
  const uint64_t seed = DrawSeed(s);
  auto products = Stream(seed, 1), pads = Stream(seed, 2), noise = Stream(seed, 3), mount = Stream(seed, 4),
       light = Stream(seed, 5), joints = Stream(seed, 6), stock = Stream(seed, 7);
  // Stock first, so the physics draw below sees every product at its final place.
  const double y_max = layout.shelf_width / 2 - 0.05;
  for (ProductPlacement& p : s.shelf) {
    const double dy = Symmetric(stock, c.stock_offset_m);
    d.stock_offset_m.push_back(dy);
    if (p.X_BO) p.X_BO->translation().y() = std::clamp(p.X_BO->translation().y() + dy, -y_max, y_max);
  }
  auto physics = [&](ProductPlacement& p) {
    p.mass_scale = Draw(products, c.mass_scale);
    p.friction_scale = Draw(products, c.friction_scale);
    p.com_offset_m = {Symmetric(products, c.com_offset_m), Symmetric(products, c.com_offset_m)};
    d.products.push_back({p.instance, p.mass_scale, p.friction_scale, p.com_offset_m});
  };
  for (ProductPlacement& p : s.tray) physics(p);
  for (ProductPlacement& p : s.shelf) physics(p);
  d.pad_friction = Draw(pads, c.pad_friction);
  d.depth_noise_scale = Draw(noise, c.depth_noise_scale);
  d.lighting = Draw(light, c.lighting);
  for (CameraConfig& cam : s.cameras) {
    cam.noise.subpixel_px *= d.depth_noise_scale;
    // Ambient infrared in proportion to the light's power washes out the pattern (ours: quadratic).
    cam.noise.dropout_fraction = std::min(0.5, cam.noise.dropout_fraction * d.lighting * d.lighting);
  }
  for (int k = 0; k < 3; ++k) {
    d.camera_translation_m[k] = Symmetric(mount, c.camera_translation_m);
    d.camera_rotation_deg[k] = Symmetric(mount, c.camera_rotation_deg);
  }
  if (!s.cameras.empty()) {  // the tray camera: what the robot is told is off by a bit more
    s.cameras.front().mounting_error_m += d.camera_translation_m;
    s.cameras.front().mounting_error_deg += d.camera_rotation_deg;
  }
  for (double& q : s.initial_joints_rad) {
    const double off = Symmetric(joints, c.initial_joint_offset_deg);
    d.initial_joint_offset_deg.push_back(off);
    q += off * M_PI / 180;
  }
}

}  // namespace restock
