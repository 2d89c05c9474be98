#include "core/io/mesh_formats.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

namespace restock {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// The whitespace-separated words of one line.
std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// The whole word as a number, or nothing (trailing characters included).
template <typename T>
std::optional<T> Number(std::string_view word) {
  T value{};
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::string Quoted(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + "'"; }

// A mesh over one of our size limits (`where` names the file and place).
Status TooMany(const std::string& where, const std::string& what, uint64_t limit) {
  return MakeError(ErrorCode::kInvalidArgument, where + ": more than " + std::to_string(limit) + " " + what +
                                                    " (the limit on one mesh)");
}

// Fan-triangulates one polygon of vertex indices (checked later by CheckMesh).
Status AddPolygon(const std::vector<int>& corners, TriangleMesh* mesh, const std::string& where) {
  if (mesh->faces.size() + corners.size() - 2 > kMaxMeshTriangles) return TooMany(where, "triangles", kMaxMeshTriangles);
  for (size_t k = 2; k < corners.size(); ++k) mesh->faces.emplace_back(corners[0], corners[k - 1], corners[k]);
  return Status::Ok();
}

// ---- OBJ ----

// One face corner, `i`, `i/t`, `i//n` or `i/t/n`, as a 0-based vertex index.
std::optional<int> ObjCorner(std::string_view word, size_t vertices_so_far) {
  const auto index = Number<long long>(word.substr(0, word.find('/')));
  if (!index || *index == 0) return std::nullopt;
  const long long resolved = *index > 0 ? *index - 1 : static_cast<long long>(vertices_so_far) + *index;
  if (resolved < 0 || resolved > INT_MAX) return std::nullopt;
  return static_cast<int>(resolved);
}

// One `v` or `f` statement into the mesh; other statements are skipped.
Status ObjStatement(const std::vector<std::string_view>& w, TriangleMesh* mesh, const std::string& where) {
  if (w[0] == "v") {
    if (w.size() < 4 || w.size() > 5) return MakeError(ErrorCode::kParseError, where + ": a vertex needs x y z [w]");
    Eigen::Vector3f v;
    for (int k = 0; k < 3; ++k) {
      const auto c = Number<float>(w[1 + k]);
      if (!c) return MakeError(ErrorCode::kParseError, where + ": " + Quoted(w[1 + k]) + " is not a number");
      v[k] = *c;
    }
    if (mesh->vertices.size() >= kMaxMeshVertices) return TooMany(where, "vertices", kMaxMeshVertices);
    mesh->vertices.push_back(v);
  } else if (w[0] == "f") {
    if (w.size() < 4) return MakeError(ErrorCode::kParseError, where + ": a face needs at least 3 corners");
    std::vector<int> corners;
    for (size_t k = 1; k < w.size(); ++k) {
      const auto c = ObjCorner(w[k], mesh->vertices.size());
      if (!c) return MakeError(ErrorCode::kParseError, where + ": " + Quoted(w[k]) + " is not a vertex index");
      corners.push_back(*c);
    }
    if (Status s = AddPolygon(corners, mesh, where); !s.ok()) return s;
  }
  return Status::Ok();
}

// ---- PLY ----

struct PlyType {
  int bytes = 0;  // 0: unknown
  bool is_float = false, is_signed = false;
};

PlyType PlyTypeNamed(std::string_view n) {
  if (n == "char" || n == "int8") return {1, false, true};
  if (n == "uchar" || n == "uint8") return {1, false, false};
  if (n == "short" || n == "int16") return {2, false, true};
  if (n == "ushort" || n == "uint16") return {2, false, false};
  if (n == "int" || n == "int32") return {4, false, true};
  if (n == "uint" || n == "uint32") return {4, false, false};
  if (n == "float" || n == "float32") return {4, true, true};
  if (n == "double" || n == "float64") return {8, true, true};
  return {};
}

struct PlyProperty {
  std::string name;
  PlyType type;        // of the value, or of a list's items
  PlyType count_type;  // a list's count; bytes == 0: a scalar
  bool is_list() const { return count_type.bytes > 0; }
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kLittleEndian, kBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t data_start = 0;  // the byte after end_header's line
};

// The header, line by line up to end_header; errors name the line.
Expected<PlyHeader> ParsePlyHeader(const std::string& bytes, const std::string& path) {
  PlyHeader h;
  bool have_format = false;
  size_t pos = 0;
  for (int line_no = 1;; ++line_no) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) return MakeError(ErrorCode::kParseError, "PLY file '" + path + "': no end_header");
    const std::string_view line(bytes.data() + pos, end - pos);
    pos = end + 1;
    const auto w = Words(line);
    const std::string where = "PLY file '" + path + "' line " + std::to_string(line_no);
    auto fail = [&](const std::string& what) { return MakeError(ErrorCode::kParseError, where + ": " + what); };
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") return fail("not a PLY file (no 'ply' line)");
    } else if (w.empty() || w[0] == "comment" || w[0] == "obj_info") {
    } else if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") return fail("expected 'format <ascii|binary_*> 1.0'");
      if (w[1] == "ascii") h.format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian") h.format = PlyFormat::kLittleEndian;
      else if (w[1] == "binary_big_endian") h.format = PlyFormat::kBigEndian;
      else return fail("unknown format " + Quoted(w[1]));
      have_format = true;
    } else if (w[0] == "element") {
      const auto count = w.size() == 3 ? Number<uint64_t>(w[2]) : std::nullopt;
      if (!count) return fail("expected 'element <name> <count>'");
      h.elements.push_back({std::string(w[1]), *count, {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) return fail("a property before any element");
      PlyProperty p;
      if (w.size() == 3) {
        p = {std::string(w[2]), PlyTypeNamed(w[1]), {}};
      } else if (w.size() == 5 && w[1] == "list") {
        p = {std::string(w[4]), PlyTypeNamed(w[3]), PlyTypeNamed(w[2])};
        if (p.count_type.bytes == 0 || p.count_type.is_float) return fail("bad list count type " + Quoted(w[2]));
      } else {
        return fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      if (p.type.bytes == 0) return fail("unknown property type");
      h.elements.back().properties.push_back(p);
    } else if (w[0] == "end_header") {
      if (!have_format) return fail("end_header before any format line");
      h.data_start = pos;
      return h;
    } else {
      return fail("unknown header keyword " + Quoted(w[0]));
    }
  }
}

// Reads one value of the data section, ASCII or binary, as a double (exact for every PLY type).
class PlyValues {
 public:
  PlyValues(const std::string& bytes, const PlyHeader& h) : bytes_(bytes), pos_(h.data_start), format_(h.format) {}

  // The next value of type `t`; nothing at the end of the data or on a malformed ASCII word.
  std::optional<double> Next(const PlyType& t) { return format_ == PlyFormat::kAscii ? NextWord(t) : NextBinary(t); }

  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::optional<double> NextWord(const PlyType& t) {
    while (pos_ < bytes_.size() && IsSpace(bytes_[pos_])) ++pos_;
    const size_t start = pos_;
    while (pos_ < bytes_.size() && !IsSpace(bytes_[pos_])) ++pos_;
    const std::string_view word(bytes_.data() + start, pos_ - start);
    if (word.empty()) return std::nullopt;
    if (t.is_float) return Number<double>(word);
    const auto v = Number<long long>(word);
    const long long lo = t.is_signed ? -(1ll << (8 * t.bytes - 1)) : 0;
    const long long hi = t.is_signed ? (1ll << (8 * t.bytes - 1)) - 1 : (1ll << (8 * t.bytes)) - 1;
    if (!v || *v < lo || *v > hi) return std::nullopt;
    return static_cast<double>(*v);
  }

  std::optional<double> NextBinary(const PlyType& t) {
    if (remaining() < static_cast<size_t>(t.bytes)) return std::nullopt;
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, t.bytes);
    pos_ += t.bytes;
    const bool file_big = format_ == PlyFormat::kBigEndian;
    const bool host_big = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
    if (file_big != host_big) std::reverse(raw, raw + t.bytes);
    if (t.is_float) return t.bytes == 4 ? Bits<float>(raw) : Bits<double>(raw);
    switch (t.bytes) {
      case 1: return t.is_signed ? Bits<int8_t>(raw) : Bits<uint8_t>(raw);
      case 2: return t.is_signed ? Bits<int16_t>(raw) : Bits<uint16_t>(raw);
      default: return t.is_signed ? Bits<int32_t>(raw) : Bits<uint32_t>(raw);
    }
  }

  template <typename T>
  static double Bits(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return static_cast<double>(v);
  }

  const std::string& bytes_;
  size_t pos_;
  PlyFormat format_;
};

// The fewest bytes one record of `e` takes in the data (a list: its count alone), at least 1.
uint64_t MinRecordBytes(const PlyElement& e, PlyFormat f) {
  uint64_t n = 0;
  for (const auto& p : e.properties)
    n += f == PlyFormat::kAscii ? 2 : static_cast<uint64_t>(p.is_list() ? p.count_type.bytes : p.type.bytes);
  return std::max<uint64_t>(n, 1);
}

// Where the vertex coordinates and face indices are among an element's properties (-1: absent).
struct PlyRoles {
  int x = -1, y = -1, z = -1, indices = -1;
};

Expected<PlyRoles> FindRoles(const PlyElement& e, const std::string& path) {
  PlyRoles r;
  for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
    const PlyProperty& p = e.properties[k];
    int* role = nullptr;
    if (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z")) role = p.name == "x" ? &r.x : p.name == "y" ? &r.y : &r.z;
    if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) role = &r.indices;
    if (role == nullptr || *role >= 0) continue;
    if (p.is_list() != (role == &r.indices))
      return MakeError(ErrorCode::kParseError, "PLY file '" + path + "': property '" + p.name + "' of element '" + e.name +
                                                   "' must be " + (p.is_list() ? "a scalar" : "a list"));
    *role = k;
  }
  if (e.name == "vertex" && (r.x < 0 || r.y < 0 || r.z < 0))
    return MakeError(ErrorCode::kParseError, "PLY file '" + path + "': the vertex element has no x, y and z");
  if (e.name == "face" && r.indices < 0)
    return MakeError(ErrorCode::kParseError, "PLY file '" + path + "': the face element has no vertex_indices list");
  return r;
}

// Every record of one element: vertices and faces into the mesh, anything else read past.
Status ReadPlyElement(const PlyElement& e, PlyFormat format, PlyValues* values, TriangleMesh* mesh, const std::string& path) {
  auto roles = FindRoles(e, path);
  if (!roles.ok()) return roles.error();
  const PlyRoles r = roles.value();
  const std::string element = "PLY file '" + path + "': element '" + e.name + "'";
  if (e.properties.empty()) return Status::Ok();  // its records take no bytes
  if (e.count > (values->remaining() + 1) / MinRecordBytes(e, format))  // + 1: the last ASCII word needs no space
    return MakeError(ErrorCode::kParseError, element + " claims " + std::to_string(e.count) + " records, more than the " +
                                                 std::to_string(values->remaining()) + " bytes left can hold");
  if (e.name == "vertex" && mesh->vertices.size() + e.count > kMaxMeshVertices) return TooMany(element, "vertices", kMaxMeshVertices);
  std::vector<int> corners;
  for (uint64_t i = 0; i < e.count; ++i) {
    auto bad = [&](const std::string& what) {
      return MakeError(ErrorCode::kParseError, element + " record " + std::to_string(i) + ": " + what);
    };
    Eigen::Vector3f v = Eigen::Vector3f::Zero();
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& p = e.properties[k];
      if (!p.is_list()) {
        const auto value = values->Next(p.type);
        if (!value) return bad("property '" + p.name + "' is missing or malformed");
        if (k == r.x || k == r.y || k == r.z) v[k == r.x ? 0 : k == r.y ? 1 : 2] = static_cast<float>(*value);
        continue;
      }
      const auto count = values->Next(p.count_type);
      if (!count || *count < 0 || *count > static_cast<double>(values->remaining()))
        return bad("list '" + p.name + "' has a missing or impossible count");
      if (k == r.indices && *count < 3) return bad("a face of " + std::to_string(static_cast<int>(*count)) + " corners");
      corners.clear();
      for (int j = 0; j < static_cast<int>(*count); ++j) {
        const auto item = values->Next(p.type);
        if (!item) return bad("list '" + p.name + "' ends early or holds a malformed value");
        if (k != r.indices) continue;
        if (!(*item >= 0 && *item <= INT_MAX) || *item != static_cast<double>(static_cast<int>(*item)))
          return bad("vertex index " + std::to_string(*item) + " is not a vertex");
        corners.push_back(static_cast<int>(*item));
      }
      if (k == r.indices)
        if (Status s = AddPolygon(corners, mesh, element); !s.ok()) return s;
    }
    if (e.name == "vertex") mesh->vertices.push_back(v);
  }
  return Status::Ok();
}

}  // namespace

Expected<TriangleMesh> DecodeObj(const std::string& bytes, const std::string& path) {
  TriangleMesh mesh;
  size_t pos = 0;
  for (int line_no = 1; pos < bytes.size(); ++line_no) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string_view line(bytes.data() + pos, end - pos);
    pos = end + 1;
    line = line.substr(0, line.find('#'));
    if (line.find('\0') != std::string_view::npos)
      return MakeError(ErrorCode::kParseError, "OBJ file '" + path + "' line " + std::to_string(line_no) + ": a NUL byte (is this an OBJ file?)");
    const auto w = Words(line);
    if (w.empty()) continue;
    if (Status s = ObjStatement(w, &mesh, "OBJ file '" + path + "' line " + std::to_string(line_no)); !s.ok()) return s.error();
  }
  if (Status s = CheckMesh(mesh, path); !s.ok()) return s.error();
  return mesh;
}

Expected<TriangleMesh> DecodePly(const std::string& bytes, const std::string& path) {
  auto header = ParsePlyHeader(bytes, path);
  if (!header.ok()) return header.error();
  const PlyHeader& h = header.value();
  const bool has_face = std::any_of(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "face"; });
  if (!has_face) return MakeError(ErrorCode::kParseError, "PLY file '" + path + "' has no face element (a point cloud? use PCD)");
  TriangleMesh mesh;
  PlyValues values(bytes, h);
  for (const PlyElement& e : h.elements)
    if (Status s = ReadPlyElement(e, h.format, &values, &mesh, path); !s.ok()) return s.error();
  if (Status s = CheckMesh(mesh, path); !s.ok()) return s.error();
  return mesh;
}

}  // namespace restock
