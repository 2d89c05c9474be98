// libFuzzer target: our OBJ reader and the mesh check on arbitrary bytes. A mesh it accepts must
// be one the sampler can use: finite, indices in range, some surface.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/io/mesh_formats.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const auto mesh = restock::DecodeObj(bytes, "fuzz.obj");
  if (mesh.ok() && (!restock::CheckMesh(mesh.value(), "fuzz.obj").ok() || !(mesh.value().SurfaceArea() > 0)))
    __builtin_trap();
  return 0;
}
