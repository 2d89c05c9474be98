// The property every mesh fuzz target checks: a mesh its reader accepts is one the sampler can
// use (finite, indices in range, some surface); anything else stops the fuzzer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/geometry/mesh.h"

namespace restock {

/// Decodes `data` with `decode` (its errors are fine) and traps on an accepted unusable mesh.
template <typename Decode>
int FuzzMeshReader(const uint8_t* data, size_t size, const std::string& file, Decode decode) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const auto mesh = decode(bytes, file);
  if (mesh.ok() && (!CheckMesh(mesh.value(), file).ok() || !(mesh.value().SurfaceArea() > 0))) __builtin_trap();
  return 0;
}

}  // namespace restock
