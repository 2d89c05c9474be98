// The benchmarks' trials in the batch store's format (batch/result_store.h): `restock bench X
// --out DIR` also writes DIR/store.sqlite, one job row per seeded unit (a scene, a trial) with
// its trials, so `restock regress` and `restock report` serve benchmarks and batches alike.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "batch/result_store.h"

namespace restock {

class BenchStore {
 public:
  /// Opens DIR/store.sqlite for the benchmark `verb` ("bench-task", ...) run as `command`; nothing
  /// when `dir` is empty. A folder that already holds a store is refused: one benchmark per store.
  BenchStore(const std::string& dir, const std::string& verb, const std::string& command);

  /// Starts timing a unit.
  void Start() { start_ = std::chrono::steady_clock::now(); }
  /// Records a finished unit (committed at once: a kill loses nothing recorded).
  void Record(const std::string& scenario, uint64_t seed, const std::map<std::string, std::string>& options,
              std::vector<TrialRow> trials);

 private:
  std::optional<ResultStore> store_;
  std::string verb_;
  size_t ordinal_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The metrics of a trial as the store keeps them: a JSON object text.
std::string MetricsText(const std::map<std::string, double>& metrics);

}  // namespace restock
