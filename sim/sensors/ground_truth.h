// Ground truth for scoring and debugging only: true product poses, per-pixel instance labels and
// the cameras' true intrinsics and extrinsics. Nothing in core/ may read these.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/sensors/renderer.h"
#include "sim/world/world.h"

namespace restock {

/// The true pose of every product instance in the robot base frame, as simulated now.
struct ProductTruth {
  std::string instance, label, role;
  int set_id = 0;
  Pose X_BO;
};
std::vector<ProductTruth> TrueProductPoses(const World& world);
/// The catalog spec of each of them, in the same order (the scenario's tray, then its shelf).
std::vector<const ProductSpec*> TrueProductSpecs(const World& world);

/// The body of product instance `instance`. Throws RestockError naming it and the world's products
/// when there is none.
int ProductBody(const World& world, const std::string& instance);

/// The pose of a body's frame, or of a site, in the world (the robot base) frame, as simulated now.
Pose BodyPose(const World& world, int body);
Pose SitePose(const World& world, int site);

/// Per-pixel product instance index into TrueProductPoses (-1: not a product).
std::vector<int> InstanceLabels(const World& world, const SegmentationImage& seg);

/// The scene record written as scene.json: scenario, products, cameras.
nlohmann::json SceneRecord(const World& world, const std::vector<CameraIntrinsics>& intrinsics);

}  // namespace restock
