// What a result records of the code and the machine that made it: the version, the host, the
// thread counts (beside a benchmark's table, in a store's job rows).
#pragma once

#include <string>

namespace restock {

/// The code's version: `git describe` when the binary was built, or "unknown".
std::string RestockVersion();

/// This machine's host name.
std::string HostName();

/// "host NAME, N hardware threads, M OpenMP threads, restock VERSION".
std::string MachineLine();

}  // namespace restock
