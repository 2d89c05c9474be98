#include "sim/cell/sensor_pictures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/sensors/ground_truth.h"
#include "sim/sensors/scene_decorations.h"

namespace restock {

// Depth-picture range from the 1st and 99th percentiles of the valid depths, rounded to 5 cm.
std::pair<double, double> DepthRange(const DepthImage& d) {
  std::vector<float> v;
  for (float z : d.depth_m)
    if (std::isfinite(z)) v.push_back(z);
  if (v.empty()) return {0.0, 1.0};
  std::sort(v.begin(), v.end());
  const double lo = std::floor(v[v.size() / 100] * 20) / 20;
  const double hi = std::ceil(v[v.size() * 99 / 100] * 20) / 20;
  return {lo, std::max(hi, lo + 0.05)};
}

Image SegmentationPicture(const World& world, const SegmentationImage& seg) {
  const std::vector<int> labels = InstanceLabels(world, seg);
  Image img(seg.width, seg.height);
  for (int v = 0; v < seg.height; ++v)
    for (int u = 0; u < seg.width; ++u) {
      const size_t i = static_cast<size_t>(v) * seg.width + u;
      img.Set(u, v, labels[i] >= 0 ? LabelColour(labels[i] + 1)
                                   : (seg.body[i] >= 0 ? Rgb{90, 90, 90} : Rgb{0, 0, 0}));
    }
  // Legend: each product's colour and instance name.
  const auto& products = world.ids().products;
  const int scale = std::max(1, seg.height / 360);
  for (size_t k = 0; k < products.size(); ++k) {
    const int y = 8 + static_cast<int>(k) * 9 * scale;
    for (int dy = 0; dy < 7 * scale; ++dy)
      for (int dx = 0; dx < 7 * scale; ++dx) img.Set(8 + dx, y + dy, LabelColour(static_cast<int>(k) + 1));
    DrawText(img, 12 + 8 * scale, y, products[k].instance, {255, 255, 255}, scale);
  }
  return img;
}

// The base-frame cloud seen from a viewpoint above and in front of the tray, coloured by height.
Image CloudPicture(const PointCloud& cloud_B, const FixtureLayout& layout) {
  SplatView view;
  view.intrinsics = IntrinsicsFromFovy(960, 720, 45);
  const Vec3 target = layout.tray_centre + Vec3(-0.1, 0, 0.05);
  view.X_FV = LookAt(target + Vec3(0.9, -1.1, 0.9), target);
  view.point_radius_px = 1;
  std::vector<Rgb> colours;
  const double z0 = layout.tray_top_z() - 0.05, z1 = layout.tray_top_z() + 0.35;
  for (const auto& p : cloud_B.points) colours.push_back(Turbo((p.z() - z0) / (z1 - z0)));
  Image img = SplatPoints(cloud_B.points, colours, view);
  // Base frame axes (x red, y green, z blue), 0.2 m long.
  Eigen::Vector2d o, a;
  const Rgb axis_colour[3] = {{220, 30, 30}, {30, 160, 30}, {30, 60, 220}};
  if (ProjectToView(view, Vec3::Zero(), &o))
    for (int k = 0; k < 3; ++k)
      if (ProjectToView(view, 0.2 * Vec3::Unit(k), &a)) DrawLine(img, o, a, axis_colour[k], 3);
  DrawText(img, 10, 10, "tray cloud in robot base frame B (colour: height)", {0, 0, 0}, 2);
  return img;
}

// The gripper from the side with its four proximity rays drawn: green hit, grey out of range.
Image ProximityPicture(MujocoBackend& backend, const ProximityReading& prox) {
  const World& w = backend.world();
  const mjData* d = w.data();
  const Vec3 tcp(d->site_xpos + 3 * w.ids().tcp_site);
  auto decorate = [&](mjvScene& scene) {
    for (int k = 0; k < 4; ++k) {
      const int s = w.ids().proximity_site[k];
      const Vec3 p(d->site_xpos + 3 * s);
      const Vec3 dir(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5], d->site_xmat[9 * s + 8]);
      const double len = prox.in_range[k] ? prox.distance_m[k] : backend.Info().proximity[k].max_range_m;
      const std::array<float, 4> colour = prox.in_range[k] ? std::array<float, 4>{0.1f, 0.9f, 0.2f, 1}
                                                           : std::array<float, 4>{0.6f, 0.6f, 0.6f, 0.6f};
      AddSegment(scene, p, p + len * dir, colour, 0.003);
      if (prox.in_range[k]) AddMarker(scene, p + len * dir, {0.9f, 0.1f, 0.1f, 1}, 0.008);
    }
  };
  Image img = backend.renderer()->RenderColourFrom(tcp + Vec3(0.45, -0.55, 0.35), tcp, 960, 720, decorate);
  for (int k = 0; k < 4; ++k) {
    char line[96];
    if (prox.in_range[k])
      std::snprintf(line, sizeof(line), "prox%d: %.3f m", k + 1, prox.distance_m[k]);
    else
      std::snprintf(line, sizeof(line), "prox%d: out of range (> %.2f m)", k + 1,
                    backend.Info().proximity[k].max_range_m);
    DrawText(img, 10, 10 + 22 * k, line, {0, 0, 0}, 2);
  }
  return img;
}

}  // namespace restock
