// What every benchmark prints beside its table so it can be reproduced: the command as run, the
// machine and its thread count, and the code's version.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace restock {

/// "host NAME, N hardware threads, M OpenMP threads, restock VERSION" (VERSION from git describe when the binary was built, or
/// "unknown").
std::string MachineLine();

/// This machine's host name.
std::string HostName();

/// The code's version (git describe when the binary was built, or "unknown").
std::string RestockVersion();

/// Adds `--threads N` to a verb whose work runs OpenMP loops (depth noise, perception): N is set as
/// OpenMP's thread count when parsed, and stored in `threads` when given (for a printed command).
/// Results never depend on it (the determinism tests check), only wall times do.
void AddThreadsOption(CLI::App* verb, int* threads = nullptr);

}  // namespace restock
