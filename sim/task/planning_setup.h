// What `restock plan` starts from: a scene's body (the simulator in this process, or a cell over
// its links), the planner's collision world for it with the OctoMap from the workspace camera,
// and the target's pose as perception finds it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/perception/recognizer.h"
#include "core/planning/camera_octomap.h"
#include "core/planning/task_planner.h"
#include "sim/cell/cell_body.h"
#include "sim/task/planning_scene.h"
#include "sim/task/scene_capture.h"

namespace restock {

struct PlanningSetupOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string method = "fast";  // OPRANSAC implementation
  std::string backend = "sim";  // or remote://HOST:PORT (docs/backend.md)
};

/// A scene ready to plan in. Owns its GL context, declared first so it outlives the renderers.
struct PlanningSetup {
  std::unique_ptr<GlContext> gl;
  std::unique_ptr<CellBody> body;         // in-process, or over a link with a twin of the cell's world
  DepthFrame frame;                       // the tray camera's capture perception ran on
  uint64_t seed = 0;
  const ProductSpec* target_spec = nullptr;
  Recognition recognition;
  Pose X_BO_perceived = Pose::Identity();
  VecX q_start;
  size_t octomap_points = 0;
  std::optional<CollisionWorld> collision_world;
  RobotBackend& robot() { return body->robot(); }
  World& world() { return body->world(); }
  Renderer& renderer() { return *body->renderer(); }
  CollisionWorld& collision() { return *collision_world; }
};

/// Builds or connects to the scene, calibrates the tray camera, recognizes and localizes `target`
/// on the tray (section 2), and maps the workspace leaving the target out. A target that is not
/// recognized comes back with `recognition.recognized` false and no collision world. Throws
/// RestockError naming what failed otherwise (an unknown target, a bad scenario, a backend that
/// does not answer or serves another scene).
PlanningSetup PreparePlanning(const PlanningSetupOptions& options, const std::string& target);

}  // namespace restock
