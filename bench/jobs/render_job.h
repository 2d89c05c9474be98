// `restock render`'s job: a scenario's world built and settled, and what its sensors see written
// with ground truth: colour, depth (colour-mapped, with a scale bar), segmentation, the tray cloud
// in the robot frame, the proximity rays, point clouds as PCD, scene.json and world.xml.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace restock {

/// What `restock render` parses.
struct RenderJobOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string out;
  double settle_s = 0.5;  // seconds of physics before capturing, so products rest
};

/// Writes the files into `out` and prints a line per camera.
void RunRenderJob(const RenderJobOptions& options);

}  // namespace restock
