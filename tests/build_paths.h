// Where the tests find the repository and the restock binary. Only tests/build_paths.cpp is
// compiled with these absolute paths, so every other test object is the same in any checkout
// (ccache reuses it; docs/reliability.md, "CI time").
#pragma once

#include <string>

namespace restock::testing {

/// The repository root the tests were built from.
std::string SourceDir();

/// Its assets/ folder: product catalogs, meshes and PC-models.
inline std::string AssetsDir() { return SourceDir() + "/assets"; }

/// The restock binary the CLI tests run (cli_tests only).
std::string RestockBinary();

}  // namespace restock::testing
