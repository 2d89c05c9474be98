// The verbs' result JSON: what a run found, then a separate `wall_time` section with what depends
// on how it was executed (wall-clock durations, the command line, the machine, the thread count).
// Everything outside `wall_time` is a function of the scenario, the seed and the code alone; the
// determinism tests (tests/cli/determinism_test.cpp) hold every verb to that, byte for byte.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/budget.h"

namespace restock {

/// True for the keys that name execution facts: `wall_s`, `*_wall_s`, `time_s`, `*_time_s` (each
/// also with a statistic's suffix, `_median`, `_p95`, `_mean`, `_min`, `_max`), `success_at_s` and
/// `*_success_at_s` (success within wall-time budgets), and `command`, `machine`, `host`, `threads`, `hardware_threads`.
bool IsWallTimeKey(const std::string& key);

/// Moves every value under a wall-time key into `doc["wall_time"]`, at the same path it had
/// (array elements with nothing to move stay null there, so indices line up). `doc` must be an
/// object without a `wall_time` key of its own.
nlohmann::json SeparateWallTime(nlohmann::json doc);

/// The inverse: puts the `wall_time` section's values back where SeparateWallTime took them from.
nlohmann::json MergeWallTime(nlohmann::json doc);

/// A 4 x 4 transform as 16 numbers, row after row.
template <typename Scalar>
nlohmann::json RowMajorJson(const Eigen::Matrix<Scalar, 4, 4>& M) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(static_cast<double>(M(r, c)));
  return v;
}

/// {"kind": ..., "queries": N, "wall_limit_seconds": S}: what result files and stores record of a
/// budget (not "wall_s": results move measured wall times, named so, to their wall_time section).
nlohmann::json BudgetJson(const BudgetSpec& budget);

/// Writes SeparateWallTime(doc) to `path`, indented; throws RestockError naming `path` when it cannot.
void WriteResultJson(const std::filesystem::path& path, const nlohmann::json& doc);

}  // namespace restock
