#include "sim/task/scene_capture.h"

namespace restock {

SceneCapture CaptureScene(Scenario scenario, const WorldPaths& paths, GlContext& gl, int camera_index,
                          double settle_s) {
  auto world = World::Build(std::move(scenario), paths);
  world->Settle(settle_s);
  SceneCapture out;
  out.backend = std::make_unique<MujocoBackend>(std::move(world), &gl);
  auto frame = out.backend->CaptureDepth(out.backend->Info().cameras.at(camera_index).name);
  if (!frame.ok()) throw RestockError(frame.error());
  out.frame = std::move(frame).value();
  return out;
}

PipelineConfig PipelineConfigForWorld(PipelineConfig config, const World& world) {
  if (!world.scenario().deck_size_m && !world.scenario().deck_near_x_m) return config;
  const FixtureLayout& L = world.layout();
  constexpr double kInside = 0.015;
  const double hx = L.tray_length_x / 2 - kInside, hy = L.tray_width_y / 2 - kInside;
  config.pass_through.min.head<2>() = Eigen::Vector2d(L.tray_centre.x() - hx, L.tray_centre.y() - hy);
  config.pass_through.max.head<2>() = Eigen::Vector2d(L.tray_centre.x() + hx, L.tray_centre.y() + hy);
  return config;
}

}  // namespace restock
