// libFuzzer target: the STL reader (binary and ASCII) on arbitrary bytes, with the
// mesh property of mesh_property.h.
#include "core/geometry/mesh.h"
#include "tests/fuzz/mesh_property.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return restock::FuzzMeshReader(data, size, "fuzz.stl", restock::DecodeStl);
}
