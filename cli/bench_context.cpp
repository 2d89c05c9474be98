#include "cli/bench_context.h"

#include <unistd.h>

#include <thread>

namespace restock {

std::string MachineLine() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
#ifdef RESTOCK_VERSION
  const char* version = RESTOCK_VERSION;
#else
  const char* version = "unknown";
#endif
  return "host " + std::string(host) + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads, restock " + version;
}

}  // namespace restock
