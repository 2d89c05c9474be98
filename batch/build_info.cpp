#include "batch/build_info.h"

#include <omp.h>
#include <unistd.h>

#include <thread>

#include "restock_version.h"  // generated at build time (CMakeLists.txt)

namespace restock {

std::string RestockVersion() { return RESTOCK_VERSION; }

std::string HostName() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return host;
}

std::string MachineLine() {
  return "host " + HostName() + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " +
         std::to_string(omp_get_max_threads()) + " OpenMP threads, restock " + RestockVersion();
}

}  // namespace restock
