// The only source compiled with the checkout's absolute path (CMakeLists.txt), so that ccache
// reuses every other object in a clone in another folder.
#include "sim/scenario/repository_root.h"

#include <cstdlib>

namespace restock {

std::string RepositoryRoot() {
  if (const char* env = std::getenv("RESTOCK_ROOT")) return env;
  return RESTOCK_SOURCE_DIR;
}

}  // namespace restock
