#include "tests/build_paths.h"

namespace restock::testing {

std::string SourceDir() { return RESTOCK_SOURCE_DIR; }

#ifdef RESTOCK_BINARY
std::string RestockBinary() { return RESTOCK_BINARY; }
#endif

}  // namespace restock::testing
