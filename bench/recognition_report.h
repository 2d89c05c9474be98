// The tables, heatmap and JSON record of `restock bench recognition` for one method's trials:
// the paper's Tables 1-3, 8 and 9 for our world.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/judge/scoring.h"

namespace restock {

inline constexpr const char* kUnrecognized = "UR";
inline constexpr const char* kNoProduct = "none";

/// One target's outcome in one scene, judged against ground truth.
struct RecognitionTrial {
  uint64_t scene_seed = 0;
  std::string target, chosen;  // chosen: the chosen cluster's true label, "none", or "UR"
  bool absent = false;         // the target is not on the tray: correct is finding nothing
  bool recognized = false, correct = false, graspable = false, localized = false;
  double fitness = 0, score = 0, t_scene = 0, t_opransac = 0, t_icp = 0;
  std::optional<PoseError> error;
  std::map<std::string, double> fitness_by_label;  // best fitness over clusters of each true label
  nlohmann::json clusters = nlohmann::json::array();  // per cluster: its true label and scores
};

/// A trial as runs.jsonl and the JSON record hold it.
nlohmann::json TrialJson(const RecognitionTrial& t);

/// What the report of one method covers: its trials on `scenes` scenes of object set `set`, the
/// set's labels in the catalog's order (the tables' rows and columns).
struct RecognitionReportInput {
  std::string method;
  std::vector<RecognitionTrial> trials;
  std::vector<std::string> labels;
  int set = 0, scenes = 0;
};

/// Prints the method's rates and tables, writes its confusion heatmap into `out_dir` (none when
/// empty) and returns its JSON record.
nlohmann::json ReportRecognition(const RecognitionReportInput& input, const std::string& out_dir);

}  // namespace restock
