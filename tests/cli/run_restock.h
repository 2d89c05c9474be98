// Runs the restock binary for the CLI tests and reads what it wrote.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/build_paths.h"

namespace restock::testing {

/// Runs `restock ARGS`, its output to `log`; returns the exit code.
inline int RunRestock(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = restock::testing::RestockBinary() + " " + args + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

/// An empty folder under the system's temporary directory (emptied if it exists).
inline std::filesystem::path FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace restock::testing
