// libFuzzer target: the STL reader (binary and ASCII) and the mesh check on arbitrary bytes. A
// mesh it accepts must be one the sampler can use: finite, indices in range, some surface.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/geometry/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const auto mesh = restock::DecodeStl(bytes, "fuzz.stl");
  if (mesh.ok() && (!restock::CheckMesh(mesh.value(), "fuzz.stl").ok() || !(mesh.value().SurfaceArea() > 0)))
    __builtin_trap();
  return 0;
}
