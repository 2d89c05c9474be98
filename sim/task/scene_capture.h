// The step every simulated perception run starts with: build the scenario's world, let the
// products settle, and capture one depth frame through the backend (noisy, as the robot sees it).
#pragma once

#include <memory>

#include "core/perception/pipeline_config.h"
#include "sim/cell/mujoco_backend.h"

namespace restock {

struct SceneCapture {
  std::unique_ptr<MujocoBackend> backend;  // kept: callers score against its world
  DepthFrame frame;
};

/// Throws RestockError on a bad scenario or a failed capture.
SceneCapture CaptureScene(Scenario scenario, const WorldPaths& paths, GlContext& gl, int camera_index = 0,
                          double settle_s = 0.5);

/// The pipeline's configuration for a world: when its scenario widens the trolley deck, the
/// PassThrough box follows the deck (the robot knows its trolley), 15 mm inside the rim as the
/// default box is inside the default deck.
PipelineConfig PipelineConfigForWorld(PipelineConfig config, const World& world);

}  // namespace restock
