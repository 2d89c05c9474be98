#include "cli/bench_context.h"

#include <unistd.h>

#include <fstream>
#include <thread>

#include "core/common/expected.h"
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
  return "host " + HostName() + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads, restock " + version;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) ThrowInvalid("cannot write --json file '" + path + "'");
  f << j.dump(2) << "\n";
}

}  // namespace restock
