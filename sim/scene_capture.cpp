#include "sim/scene_capture.h"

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

}  // namespace restock
