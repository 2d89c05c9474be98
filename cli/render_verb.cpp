// `restock render`: builds a scenario's world and writes what its sensors see, with ground truth.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "batch/result_json.h"
#include "cli/common_options.h"
#include "cli/verbs.h"
#include "core/io/pcd_io.h"
#include "core/viz/picture.h"
#include "sim/scenario/repository_root.h"
#include "sim/sensors/ground_truth.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/sensors/scene_decorations.h"

namespace restock {
namespace {

struct RenderOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string out;
  double settle_s = 0.5;
};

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

void RunRender(const RenderOptions& opt) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadScenario(opt.scenario, paths.assets_dir);
  if (opt.seed) OverrideSeed(scenario, *opt.seed);
  std::unique_ptr<World> world = World::Build(std::move(scenario), paths);
  world->Settle(opt.settle_s);
  GlContext gl;
  MujocoBackend backend(std::move(world), &gl);
  const World& w = backend.world();
  const std::filesystem::path out(opt.out);
  std::filesystem::create_directories(out);
  auto file = [&](const std::string& name) { return (out / name).string(); };

  std::vector<CameraIntrinsics> intrinsics;
  for (size_t c = 0; c < backend.Info().cameras.size(); ++c) {
    const CameraInfo& cam = backend.Info().cameras[c];
    intrinsics.push_back(cam.intrinsics);
    auto frame = backend.CaptureDepth(cam.name);
    if (!frame.ok()) throw RestockError(frame.error());
    const DepthImage& depth = frame.value().image;
    ThrowIfError(WritePng(backend.renderer()->RenderColour(static_cast<int>(c)), file("colour_" + cam.name + ".png")));
    const auto [lo, hi] = DepthRange(depth);
    ThrowIfError(WritePng(DepthPicture(depth, lo, hi), file("depth_" + cam.name + ".png")));
    ThrowIfError(WritePng(SegmentationPicture(w, backend.renderer()->RenderSegmentation(static_cast<int>(c))),
                   file("segmentation_" + cam.name + ".png")));
    const PointCloud cloud_C = Deproject(depth);
    const PointCloud cloud_B = Transform(cloud_C, cam.X_BC_nominal);
    ThrowIfError(WritePcd(cloud_C, file("cloud_" + cam.name + "_camera.pcd")));
    ThrowIfError(WritePcd(cloud_B, file("cloud_" + cam.name + "_base.pcd")));
    if (cam.name == "tray") ThrowIfError(WritePng(CloudPicture(cloud_B, w.layout()), file("cloud_tray_base.png")));
    std::cout << "camera " << cam.name << ": " << depth.intrinsics.width << "x" << depth.intrinsics.height
              << ", " << cloud_C.CountFinite() << " valid points\n";
  }
  auto prox = backend.ReadProximity();
  if (!prox.ok()) throw RestockError(prox.error());
  ThrowIfError(WritePng(ProximityPicture(backend, prox.value()), file("proximity_rays.png")));

  nlohmann::json scene = SceneRecord(w, intrinsics);
  WriteResultJson(file("scene.json"), scene);
  std::ofstream(file("world.xml")) << BuildWorldXml(w.scenario(), w.layout(), paths, out.string());
  std::cout << "wrote " << out.string() << ": colour_*.png depth_*.png segmentation_*.png "
            << "cloud_tray_base.png proximity_rays.png cloud_*.pcd scene.json world.xml\n";
}

}  // namespace

void AddRenderVerb(CLI::App& app) {
  // The options live as long as the callback that reads them.
  auto opt_ptr = std::make_shared<RenderOptions>();
  RenderOptions& opt = *opt_ptr;
  opt.scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand(
      "render", "Build a scenario's world and write pictures of what its sensors see: colour, "
                "depth (colour-mapped, with a scale bar), ground-truth segmentation, the tray point "
                "cloud in the robot frame, the proximity rays; point clouds as PCD; scene.json with "
                "true product poses and camera intrinsics/extrinsics");
  verb->add_option("--scenario", opt.scenario, "Scenario YAML file (default: scenes/default.yaml)")
      ->check(CLI::ExistingFile);
  verb->add_option("--seed", opt.seed, "Override the scenario's seed (placement and sensor noise)");
  AddThreadsOption(verb);
  verb->add_option("--out", opt.out, "Folder to write into (created)")->required();
  verb->add_option("--settle", opt.settle_s, "Seconds of physics before capturing, so products rest (default 0.5)")
      ->check(CLI::Range(0.0, 10.0));
  verb->callback([opt_ptr] { RunRender(*opt_ptr); });
}

}  // namespace restock
