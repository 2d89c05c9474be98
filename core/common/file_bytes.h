// Whole files into memory, bounded: the first step of every checked reader (docs/reliability.md).
#pragma once

#include <cstdint>
#include <string>

#include "core/common/expected.h"

namespace restock {

/// A file's bytes. Errors: it cannot be opened or read (kNotFound), or it is larger than
/// `max_bytes` (kInvalidArgument, naming both sizes), checked before anything is read.
Expected<std::string> ReadFileBytes(const std::string& path, uint64_t max_bytes);

}  // namespace restock
