// Shortcutting of a valid joint path on the planners' shared validity test: what OMPL's
// PathSimplifier does (vertex reduction, random shortcuts between points on segments), written
// here because OMPL's draws from a per-instance generator seeded from its process-wide sequence,
// so the same call twice in one process smooths differently; ours takes a seed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/planning/path_validity.h"

namespace restock {

/// How hard to try (docs/planning.md).
struct ShortcutConfig {
  int random_shortcuts = 40;  // attempts between random points on the path (ours)
  uint64_t seed = 1;
};

/// A path through fewer waypoints and no longer than `path`: first each kept vertex joined
/// straight to the farthest later vertex it reaches validly, then random shortcuts between points
/// on two segments, each kept only if valid (checked as PathPasses checks, at `step_rad`). Stops
/// at the budget with what it has. Precondition: `path` is valid; the result then is too.
std::vector<VecX> ShortcutPath(std::vector<VecX> path, double step_rad, const StateTest& valid,
                               const ShortcutConfig& config = {}, const Budget& budget = {});

}  // namespace restock
