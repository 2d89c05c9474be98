// `restock recognize`'s job: the hybrid pipeline (section 2.2) on one simulated scene, judged
// against the simulator's ground truth, or on a recorded cloud against given models.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace restock {

/// What `restock recognize` parses.
struct RecognizeJobOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  std::string target;
  std::string method = "fast";  // "paper" takes minutes on a real capture
  std::string config;               // pipeline parameters YAML; empty: the built-in ones
  std::string out;
  std::string cloud;                // a recorded cloud instead of a simulated scene
  std::vector<std::string> models;  // PC-models or meshes for a recorded cloud
};

/// Recognises and localises the target, writes result.json (printed too) and the pictures of
/// Figures 8, 11 and 12 into `out`. Throws RestockError on bad input or a failed stage.
void RunRecognizeJob(const RecognizeJobOptions& options);

}  // namespace restock
