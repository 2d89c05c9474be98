#include "cli/bench_context.h"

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
  const char* version = RESTOCK_VERSION;
  return "host " + HostName() + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " +
         std::to_string(omp_get_max_threads()) + " OpenMP threads, restock " + version;
}

void AddThreadsOption(CLI::App* verb, int* threads) {
  verb->add_option_function<int>(
          "--threads",
          [threads](int n) {
            if (threads) *threads = n;
            omp_set_num_threads(n);
          },
          "OpenMP threads (default: every hardware thread); only wall times depend on it")
      ->check(CLI::Range(1, 256));
}

}  // namespace restock
