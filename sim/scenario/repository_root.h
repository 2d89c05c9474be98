// Where the checkout is: the root that scenario, asset and robot paths are relative to.
#pragma once

#include <string>

namespace restock {

/// The repository root found at build time (RESTOCK_SOURCE_DIR), or the RESTOCK_ROOT environment
/// variable when set.
std::string RepositoryRoot();

}  // namespace restock
