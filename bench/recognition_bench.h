// `restock bench recognition`: the paper's recognition tables (1-3, 8, 9) for our world, scored
// against ground truth, for one method or several side by side on the same segmented scenes.
#pragma once

#include <cstdint>
#include <string>

namespace restock {

/// The benchmark's options, as `restock bench recognition` parses them.
struct RecognitionBenchOptions {
  int set = 2;
  int scenes = 0;  // 0: the paper's count (50 for set 1, 20 for set 2)
  uint64_t seed = 1;
  std::string method = "fast";  // paper | fast | vfh | local | both (paper, fast) | all
  std::string scenario;  // default: scenes/bench_set<N>.yaml
  std::string config;    // pipeline parameters YAML (default: built-in)
  std::string json;      // the summary as one JSON object
  std::string out;       // heatmaps, trials_set<N>_<method>.jsonl and store.sqlite
  bool present_only = false;  // the paper's protocol: only products on the tray are asked for
};

/// Runs every method on the scenes, prints the tables and writes what the options ask for.
void RunRecognitionBench(const RecognitionBenchOptions& options);

}  // namespace restock
