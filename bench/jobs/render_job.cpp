#include "bench/jobs/render_job.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "batch/result_json.h"
#include "core/io/pcd_io.h"
#include "core/viz/picture.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/cell/sensor_pictures.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/scene_draw.h"

namespace restock {

void RunRenderJob(const RenderJobOptions& opt) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario scenario = LoadReachableScenario(opt.scenario, opt.seed, paths);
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

}  // namespace restock
