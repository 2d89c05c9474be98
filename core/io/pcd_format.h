// A checked reader of the PCD format (PCL's file format, version 0.7: ASCII, binary and
// binary_compressed data, any field layout). Ours because PCL 1.13's reader trusts the header:
// an empty file or random bytes named .pcd crash it. Every size is checked against the
// file's real length, in 64-bit arithmetic, before anything is allocated or read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace restock {

/// One FIELDS entry: name, bytes per element (SIZE), I/U/F (TYPE) and elements (COUNT).
struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
};

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

/// A validated header: fields, organisation and where the data starts.
struct PcdHeader {
  std::vector<PcdField> fields;
  uint64_t width = 0, height = 0, points = 0;
  PcdData data = PcdData::kAscii;
  size_t data_offset = 0;  // bytes from the file's start to the first data byte
  size_t PointBytes() const;
  int FieldIndex(const std::string& name) const;  // -1 when absent
};

/// What a PCD file may hold (resource limits, ours): 10 million points is 10 times a 1280x720
/// depth frame; 40 million values (320 MB decoded) is x, y, z, and a normal or colour, for each;
/// a file of 512 MB is read no further. A file claiming more fails before anything is allocated.
struct PcdLimits {
  uint64_t max_points = 10'000'000;
  uint64_t max_values = 40'000'000;
  uint64_t max_file_bytes = 512ull << 20;
};

/// The decoded points: `values` holds, per point, one double per element of `fields` in order
/// (point-major). NaN stays NaN; an infinite value is an error naming the point and field.
struct PcdTable {
  PcdHeader header;
  std::vector<double> values;
  size_t stride = 0;  // doubles per point
};

/// Parses and checks the header of `bytes` (a whole file's content); `path` is for the errors.
Expected<PcdHeader> ParsePcdHeader(const std::string& bytes, const std::string& path,
                                   const PcdLimits& limits = {});

/// Parses, checks and decodes a whole PCD file's content. Errors name `path` and what is wrong:
/// a missing or malformed header line, mismatched field lists, a size that overflows or exceeds
/// the limits or the file, a short or corrupt compressed block, an unparsable ASCII value.
Expected<PcdTable> DecodePcd(const std::string& bytes, const std::string& path, const PcdLimits& limits = {});

}  // namespace restock
