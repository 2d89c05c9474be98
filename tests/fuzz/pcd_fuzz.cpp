// libFuzzer target: the checked PCD reader (core/io/pcd_format.h) on arbitrary bytes. It must
// return a table or an error for every input, within the limits, and never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/pcd_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  restock::PcdLimits limits;
  limits.max_points = 100'000;  // keep each run small; the limit logic is the same
  limits.max_values = 400'000;
  const auto table = restock::DecodePcd(bytes, "fuzz.pcd", limits);
  if (table.ok() && table.value().values.size() != table.value().header.points * table.value().stride) __builtin_trap();
  return 0;
}
