// Typed, validated reads of YAML fields whose errors name the file, the field path and the value.
// Used by every loader at the user-input boundary (catalogs, scenarios, configs).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace restock {

/// The largest YAML file read (ours: 1 MB; the largest scene or catalog is a few kB, and a 1 MB
/// file already costs yaml-cpp about 200 MB of nodes).
constexpr uint64_t kMaxYamlBytes = 1ull << 20;

/// A YAML node together with where it came from, e.g. file "scenes/a.yaml", path "camera.pose".
class Field {
 public:
  Field(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  /// Opens a file; a missing file, one over kMaxYamlBytes or a YAML syntax error throws
  /// RestockError naming it.
  static Field Load(const std::string& file);

  /// The same from text already in memory; `file` names it in errors.
  static Field Parse(const std::string& text, const std::string& file);

  bool Has(const std::string& key) const;
  Field operator[](const std::string& key) const;  // required child: throws if absent
  Field At(size_t index) const;
  size_t Size() const;  // sequence length; throws if not a sequence
  /// Size(), refused with an error naming the field when the list holds more than `max` entries:
  /// the resource limit of a list before anything is built from it.
  size_t SizeAtMost(size_t max) const;
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }

  double AsDouble() const;  // finite number, else throws
  int AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubles(size_t expected_size = 0) const;  // 0: any length
  Eigen::Vector3d AsVec3() const;  // exactly three finite numbers

  // Optional children with defaults.
  double Get(const std::string& key, double fallback) const;
  int Get(const std::string& key, int fallback) const;
  bool Get(const std::string& key, bool fallback) const;
  std::string Get(const std::string& key, const std::string& fallback) const;

  /// The keys of a map, in file order; throws if not a map.
  std::vector<std::string> Keys() const;

  /// Rejects keys outside `allowed`, so a typo never silently falls back to a default.
  void RequireKeysIn(const std::vector<std::string>& allowed) const;

  /// Throws RestockError "<file>: field '<path>': <what>".
  [[noreturn]] void Fail(const std::string& what) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string ValueText() const;  // the scalar as written, for messages

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Throws unless lo <= value <= hi, naming the field and the value.
double CheckRange(const Field& f, double value, double lo, double hi);

/// The optional child `key` of `f` within [lo, hi] (an error names the child), or `fallback`.
double GetInRange(const Field& f, const std::string& key, double fallback, double lo, double hi);

}  // namespace restock
