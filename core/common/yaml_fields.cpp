#include "core/common/yaml_fields.h"

#include "core/common/file_bytes.h"
#include "core/common/printable.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace restock {

Field Field::Load(const std::string& file) {
  if (!std::ifstream(file))
    throw RestockError(MakeError(ErrorCode::kNotFound, "file '" + file + "' does not exist"));
  auto text = ReadFileBytes(file, kMaxYamlBytes);
  if (!text.ok()) throw RestockError(text.error());
  return Parse(text.value(), file);
}

Field Field::Parse(const std::string& text, const std::string& file) {
  try {
    return Field(YAML::Load(text), file, "");
  } catch (const YAML::Exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, file + ": YAML syntax error at line " +
                                                             std::to_string(e.mark.line + 1) +
                                                             ": " + Printable(e.msg, 200)));
  }
}

void Field::Fail(const std::string& what) const {
  throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                               file_ + ": field '" + (path_.empty() ? "<root>" : path_) + "': " +
                                   what));
}

std::string Field::ValueText() const {
  if (node_.IsScalar()) return "'" + Printable(node_.Scalar(), 80) + "'";
  std::ostringstream out;
  out << node_;
  return "'" + Printable(out.str(), 80) + "'";
}

bool Field::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

Field Field::operator[](const std::string& key) const {
  if (!node_.IsMap()) Fail("expected a map with key '" + key + "'");
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!Has(key)) Field(YAML::Node(), file_, child).Fail("is required but missing");
  return Field(node_[key], file_, child);
}

Field Field::At(size_t index) const {
  return Field(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

size_t Field::Size() const {
  if (!node_.IsSequence()) Fail("expected a list, got " + ValueText());
  return node_.size();
}

size_t Field::SizeAtMost(size_t max) const {
  const size_t n = Size();
  if (n > max) Fail(std::to_string(n) + " entries, more than the limit of " + std::to_string(max));
  return n;
}

double Field::AsDouble() const {
  double v = 0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v))
    Fail("expected a number, got " + ValueText());
  if (!std::isfinite(v)) Fail("expected a finite number, got " + ValueText());
  return v;
}

int Field::AsInt() const {
  long long v = 0;
  if (!node_.IsScalar() || !YAML::convert<long long>::decode(node_, v))
    Fail("expected an integer, got " + ValueText());
  return static_cast<int>(v);
}

bool Field::AsBool() const {
  bool v = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v))
    Fail("expected true or false, got " + ValueText());
  return v;
}

std::string Field::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string, got " + ValueText());
  return node_.Scalar();
}

std::vector<double> Field::AsDoubles(size_t expected_size) const {
  const size_t n = Size();
  if (expected_size && n != expected_size)
    Fail("expected a list of " + std::to_string(expected_size) + " numbers, got " +
         std::to_string(n));
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(At(i).AsDouble());
  return out;
}

double Field::Get(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].AsDouble() : fallback;
}
int Field::Get(const std::string& key, int fallback) const {
  return Has(key) ? (*this)[key].AsInt() : fallback;
}
bool Field::Get(const std::string& key, bool fallback) const {
  return Has(key) ? (*this)[key].AsBool() : fallback;
}
std::string Field::Get(const std::string& key, const std::string& fallback) const {
  return Has(key) ? (*this)[key].AsString() : fallback;
}

std::vector<std::string> Field::Keys() const {
  if (!node_.IsMap()) Fail("expected a map, got " + ValueText());
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(kv.first.Scalar());
  return keys;
}

void Field::RequireKeysIn(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("expected a map, got " + ValueText());
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Field(kv.second, file_, path_.empty() ? key : path_ + "." + key)
          .Fail("unknown field (allowed here: " + list + ")");
    }
  }
}

Eigen::Vector3d Field::AsVec3() const {
  const auto v = AsDoubles(3);
  return {v[0], v[1], v[2]};
}

double GetInRange(const Field& f, const std::string& key, double fallback, double lo, double hi) {
  return f.Has(key) ? CheckRange(f[key], f[key].AsDouble(), lo, hi) : fallback;
}

double CheckRange(const Field& f, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream out;
    out << "value " << value << " is outside [" << lo << ", " << hi << "]";
    f.Fail(out.str());
  }
  return value;
}

}  // namespace restock
