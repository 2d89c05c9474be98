// Checks on a compiled MuJoCo model before anything is allocated from it: a hostile
// MJCF must not make mj_makeData overflow MuJoCo's int sizes or exhaust memory.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "core/common/expected.h"

namespace restock {

/// The most memory one mjData may take (ours: 1 GB; the default world needs about 60 MB, and
/// MuJoCo 2.2.2 sizes its buffer in an int, so more than 2 GB would overflow).
constexpr double kMaxMjDataBytes = 1024.0 * 1024 * 1024;

/// An upper bound on the bytes mj_makeData allocates for `m` (its buffer and stack), from the
/// sizes mjxmacro.h gives each array (njmax rows grow as njmax^2), computed in doubles.
double MjDataBytesBound(const mjModel* m);

/// An error naming `file` and the size fields (njmax, nconmax, nstack, nuserdata) when
/// MjDataBytesBound(m) exceeds kMaxMjDataBytes.
Status CheckModelSizes(const mjModel* m, const std::string& file);

}  // namespace restock
