// libFuzzer target: our PLY reader (ASCII and both binary byte orders) on arbitrary bytes, with the
// mesh property of mesh_property.h.
#include "core/io/mesh_formats.h"
#include "tests/fuzz/mesh_property.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return restock::FuzzMeshReader(data, size, "fuzz.ply", restock::DecodePly);
}
