// What `restock plan` and `restock bench planning` both start from: a simulated scene, the
// planner's collision world for it with the OctoMap from the workspace camera, and (for `plan`)
// the target's pose as perception finds it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/perception/recognizer.h"
#include "core/planning/camera_octomap.h"
#include "core/planning/task_planner.h"
#include "sim/planning_scene.h"
#include "sim/scene_capture.h"

namespace restock {

struct PlanningSetupOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string method = "fast";  // OPRANSAC implementation
};

/// A scene ready to plan in. Owns its GL context, declared first so it outlives the renderer.
struct PlanningSetup {
  std::unique_ptr<GlContext> gl;
  SceneCapture capture;
  uint64_t seed = 0;
  const ProductSpec* target_spec = nullptr;
  Recognition recognition;
  Pose X_BO_perceived = Pose::Identity();
  VecX q_start;
  size_t octomap_points = 0;
  std::optional<CollisionWorld> collision_world;
  MujocoBackend& backend() { return *capture.backend; }
  CollisionWorld& collision() { return *collision_world; }
};

/// Builds the scene, calibrates the tray camera, recognizes and localizes `target` on the tray
/// (section 2), and maps the workspace leaving the target out. A target that is not recognized
/// comes back with `recognition.recognized` false and no collision world. Throws RestockError
/// naming what failed otherwise (an unknown target, a bad scenario).
PlanningSetup PreparePlanning(const PlanningSetupOptions& options, const std::string& target);

}  // namespace restock
