#include "core/io/pcd_format.h"

#include <pcl/io/lzf.h>

#include "core/common/printable.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace restock {
namespace {

Error Bad(const std::string& path, const std::string& what) {
  return MakeError(ErrorCode::kParseError, "PCD file '" + path + "': " + what);
}

std::vector<std::string> PcdWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// A whole non-negative decimal integer within `max`, or nothing.
bool ParseCount(const std::string& s, uint64_t max, uint64_t& out) {
  if (s.empty() || s.size() > 20) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    const uint64_t digit = static_cast<uint64_t>(c - '0');
    if (v > (max - digit) / 10) return false;
    v = v * 10 + digit;
  }
  out = v;
  return true;
}

bool ValidType(const PcdField& f) {
  if (f.type == 'F') return f.size == 4 || f.size == 8;
  if (f.type == 'I' || f.type == 'U') return f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
  return false;
}

// One element of a binary field as a double.
double Element(const unsigned char* p, const PcdField& f) {
  switch (f.type) {
    case 'F': {
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      double v; std::memcpy(&v, p, 8); return v;
    }
    case 'I':
      switch (f.size) {
        case 1: { int8_t v; std::memcpy(&v, p, 1); return v; }
        case 2: { int16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { int32_t v; std::memcpy(&v, p, 4); return v; }
        default: { int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
    default:
      switch (f.size) {
        case 1: return *p;
        case 2: { uint16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: { uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
  }
}

// The header's per-field lists: FIELDS, SIZE, TYPE, COUNT, checked against each other.
Status ReadFieldLists(const std::vector<std::vector<std::string>>& lists, const std::string& path,
                      std::vector<PcdField>& fields) {
  const auto& names = lists[0];
  for (int k = 1; k < 4; ++k)
    if (!lists[k].empty() && lists[k].size() != names.size())
      return Bad(path, std::string(k == 1 ? "SIZE" : k == 2 ? "TYPE" : "COUNT") + " has " +
                           std::to_string(lists[k].size()) + " entries for " + std::to_string(names.size()) + " FIELDS");
  if (lists[1].empty() || lists[2].empty()) return Bad(path, "the header has no SIZE or no TYPE line");
  for (size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = names[i];
    uint64_t size = 0, count = 1;
    if (!ParseCount(lists[1][i], 8, size)) return Bad(path, "field '" + Printable(f.name) + "': SIZE '" + Printable(lists[1][i]) + "'");
    f.size = static_cast<int>(size);
    if (lists[2][i].size() != 1) return Bad(path, "field '" + Printable(f.name) + "': TYPE '" + Printable(lists[2][i]) + "'");
    f.type = lists[2][i][0];
    if (!lists[3].empty() && (!ParseCount(lists[3][i], 1'000'000, count) || count == 0))
      return Bad(path, "field '" + Printable(f.name) + "': COUNT '" + Printable(lists[3][i]) + "'");
    f.count = static_cast<int>(count);
    if (!ValidType(f))
      return Bad(path, "field '" + Printable(f.name) + "': TYPE " + Printable(std::string(1, f.type)) + " of SIZE " + lists[1][i] +
                           " (F is 4 or 8 bytes, I and U 1, 2, 4 or 8)");
    fields.push_back(f);
  }
  return Status::Ok();
}

// A decoded value must be finite or NaN (a missing point); infinity is a corrupt file.
Status CheckValue(double v, uint64_t point, const PcdField& f, const std::string& path) {
  if (std::isinf(v))
    return Bad(path, "point " + std::to_string(point) + ", field '" + Printable(f.name) + "': infinite value");
  return Status::Ok();
}

Status DecodeAscii(const std::string& bytes, const std::string& path, PcdTable& t) {
  const PcdHeader& h = t.header;
  std::istringstream in(bytes.substr(h.data_offset));
  std::string line;
  uint64_t point = 0;
  while (point < h.points && std::getline(in, line)) {
    const auto words = PcdWords(line);
    if (words.empty()) continue;
    if (words.size() != t.stride)
      return Bad(path, "point " + std::to_string(point) + " has " + std::to_string(words.size()) + " values, not " +
                           std::to_string(t.stride));
    size_t k = 0;
    for (const PcdField& f : h.fields)
      for (int e = 0; e < f.count; ++e, ++k) {
        const char* s = words[k].c_str();
        char* end = nullptr;
        const double v = std::strtod(s, &end);
        if (end == s || *end != '\0')
          return Bad(path, "point " + std::to_string(point) + ", field '" + Printable(f.name) + "': '" + Printable(words[k]) + "' is not a number");
        if (Status st = CheckValue(v, point, f, path); !st.ok()) return st;
        t.values.push_back(v);
      }
    ++point;
  }
  if (point < h.points)
    return Bad(path, "the header claims " + std::to_string(h.points) + " points, the data holds " + std::to_string(point));
  return Status::Ok();
}

// Point-major records (binary) or field-major columns (binary_compressed, after LZF) to values.
Status DecodeRecords(const unsigned char* data, bool field_major, const std::string& path, PcdTable& t) {
  const PcdHeader& h = t.header;
  const size_t point_bytes = h.PointBytes();
  t.values.resize(h.points * t.stride);
  size_t field_offset = 0, column = 0;
  for (const PcdField& f : h.fields) {
    const size_t bytes = static_cast<size_t>(f.size) * f.count;
    for (uint64_t p = 0; p < h.points; ++p) {
      const unsigned char* at = field_major ? data + field_offset * h.points + p * bytes
                                            : data + p * point_bytes + field_offset;
      for (int e = 0; e < f.count; ++e) {
        const double v = Element(at + static_cast<size_t>(e) * f.size, f);
        if (Status st = CheckValue(v, p, f, path); !st.ok()) return st;
        t.values[p * t.stride + column + e] = v;
      }
    }
    field_offset += bytes;
    column += f.count;
  }
  return Status::Ok();
}

}  // namespace

size_t PcdHeader::PointBytes() const {
  size_t n = 0;
  for (const auto& f : fields) n += static_cast<size_t>(f.size) * f.count;
  return n;
}

int PcdHeader::FieldIndex(const std::string& name) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

Expected<PcdHeader> ParsePcdHeader(const std::string& bytes, const std::string& path, const PcdLimits& limits) {
  if (bytes.empty()) return Bad(path, "the file is empty");
  PcdHeader h;
  std::vector<std::vector<std::string>> lists(4);  // FIELDS, SIZE, TYPE, COUNT
  bool have_width = false, have_height = false, have_points = false;
  size_t pos = 0;
  for (int line_no = 1;; ++line_no) {
    if (pos >= bytes.size()) return Bad(path, "the header ends before its DATA line");
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    if (end - pos > 1'000'000) return Bad(path, "header line " + std::to_string(line_no) + " is over 1 MB long");
    const std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.find('\0') != std::string::npos) return Bad(path, "header line " + std::to_string(line_no) + " holds a NUL byte: not a PCD header");
    const auto words = PcdWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> args(words.begin() + 1, words.end());
    const std::string where = "header line " + std::to_string(line_no) + " (" + Printable(key) + ")";
    if (key == "VERSION" || key == "VIEWPOINT") continue;  // VIEWPOINT's pose is not used here
    if (key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT") {
      const int k = key == "FIELDS" ? 0 : key == "SIZE" ? 1 : key == "TYPE" ? 2 : 3;
      if (args.empty() || args.size() > 10'000) return Bad(path, where + ": expected 1 to 10000 entries");
      lists[k] = args;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      uint64_t v = 0;
      if (args.size() != 1 || !ParseCount(args[0], std::numeric_limits<uint32_t>::max(), v))
        return Bad(path, where + ": expected one whole number below 2^32");
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
      (key == "WIDTH" ? have_width : key == "HEIGHT" ? have_height : have_points) = true;
    } else if (key == "DATA") {
      if (args.size() != 1) return Bad(path, where + ": expected ascii, binary or binary_compressed");
      if (args[0] == "ascii") h.data = PcdData::kAscii;
      else if (args[0] == "binary") h.data = PcdData::kBinary;
      else if (args[0] == "binary_compressed") h.data = PcdData::kBinaryCompressed;
      else return Bad(path, where + ": '" + args[0] + "' is not ascii, binary or binary_compressed");
      h.data_offset = std::min(pos, bytes.size());
      break;
    } else {
      return Bad(path, where + ": unknown header key (is this a PCD file?)");
    }
  }
  if (lists[0].empty()) return Bad(path, "the header has no FIELDS line");
  if (Status s = ReadFieldLists(lists, path, h.fields); !s.ok()) return s.error();
  if (!have_width) return Bad(path, "the header has no WIDTH line");
  if (!have_height) h.height = 1;
  if (!have_points) h.points = h.width * h.height;
  if (h.width * h.height != h.points)  // both below 2^32: the product fits in 64 bits
    return Bad(path, "WIDTH x HEIGHT = " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                         " is not POINTS = " + std::to_string(h.points));
  if (h.points > limits.max_points)
    return MakeError(ErrorCode::kInvalidArgument, "PCD file '" + path + "': claims " + std::to_string(h.points) +
                                                      " points, over the limit of " + std::to_string(limits.max_points));
  return h;
}

Expected<PcdTable> DecodePcd(const std::string& bytes, const std::string& path, const PcdLimits& limits) {
  auto header = ParsePcdHeader(bytes, path, limits);
  if (!header.ok()) return header.error();
  PcdTable t;
  t.header = header.value();
  const PcdHeader& h = t.header;
  for (const auto& f : h.fields) t.stride += f.count;
  // Every size below is at most 2^32 points x 10^4 fields x 10^6 elements x 8 bytes: checked
  // against the limits and the file before it is used.
  const uint64_t point_bytes = h.PointBytes();
  if (h.points > 0 && point_bytes > (std::numeric_limits<uint64_t>::max() / 2) / h.points)
    return Bad(path, "the data size overflows");
  const uint64_t data_bytes = h.points * point_bytes;
  const uint64_t available = bytes.size() - h.data_offset;
  if (h.points * t.stride > limits.max_values)
    return MakeError(ErrorCode::kInvalidArgument, "PCD file '" + path + "': " + std::to_string(h.points) + " points of " +
                                                      std::to_string(t.stride) + " values each is over the limit of " +
                                                      std::to_string(limits.max_values) + " values");
  if (h.data == PcdData::kAscii) {
    t.values.reserve(std::min<uint64_t>(h.points * t.stride, available));
    if (Status s = DecodeAscii(bytes, path, t); !s.ok()) return s.error();
    return t;
  }
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + h.data_offset;
  if (h.data == PcdData::kBinary) {
    if (available < data_bytes)
      return Bad(path, "the header claims " + std::to_string(data_bytes) + " data bytes, the file holds " +
                           std::to_string(available));
    if (Status s = DecodeRecords(data, false, path, t); !s.ok()) return s.error();
    return t;
  }
  uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
  if (available < sizeof(sizes)) return Bad(path, "the compressed block's sizes are missing");
  std::memcpy(sizes, data, sizeof(sizes));
  if (sizes[1] != data_bytes)
    return Bad(path, "the compressed block unpacks to " + std::to_string(sizes[1]) + " bytes, the header needs " +
                         std::to_string(data_bytes));
  // LZF encodes at most 264 bytes in a 3-byte back-reference: no block unpacks beyond 88 times.
  if (static_cast<uint64_t>(sizes[1]) > 88 * static_cast<uint64_t>(sizes[0]) + 8)
    return Bad(path, "the compressed block claims to unpack " + std::to_string(sizes[0]) + " bytes into " +
                         std::to_string(sizes[1]) + ", more than LZF can");
  if (sizes[0] > available - sizeof(sizes))
    return Bad(path, "the compressed block claims " + std::to_string(sizes[0]) + " bytes, the file holds " +
                         std::to_string(available - sizeof(sizes)));
  std::vector<unsigned char> unpacked(data_bytes);
  if (data_bytes > 0 &&
      pcl::lzfDecompress(data + sizeof(sizes), sizes[0], unpacked.data(), sizes[1]) != sizes[1])
    return Bad(path, "the compressed block is corrupt (LZF)");
  if (Status s = DecodeRecords(unpacked.data(), true, path, t); !s.ok()) return s.error();
  return t;
}

}  // namespace restock
