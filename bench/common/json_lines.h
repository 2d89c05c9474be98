// A benchmark's runs as they finish, one JSON object per line (runs.jsonl).
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace restock {

/// A JSON-lines file, each line flushed as it is appended, so a kill loses nothing finished.
/// A default-made one (a benchmark without --out) writes nothing.
class JsonLines {
 public:
  JsonLines() = default;
  /// Creates `dir` if needed and opens dir/name for writing; throws RestockError naming the file
  /// when it cannot.
  JsonLines(const std::string& dir, const std::string& name);

  /// Appends `record` as one line (nothing without a file).
  void Append(const nlohmann::json& record);

 private:
  std::ofstream file_;
};

}  // namespace restock
