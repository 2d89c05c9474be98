// What every benchmark prints beside its table so it can be reproduced: the command as run, the
// machine and its thread count, and the code's version.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace restock {

/// "host NAME, N hardware threads, restock VERSION" (VERSION from git describe when the binary was built, or
/// "unknown").
std::string MachineLine();

/// This machine's host name.
std::string HostName();

/// The code's version (git describe when the binary was built, or "unknown").
std::string RestockVersion();

/// Writes `j` to the --json file `path`; throws RestockError naming it when it cannot.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace restock
