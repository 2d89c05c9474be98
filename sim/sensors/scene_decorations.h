// Extra geometry drawn into rendered debug pictures (rays, paths, frames); never simulated.
#pragma once

#include <mujoco/mujoco.h>

#include <array>

#include "core/geometry/pose.h"

namespace restock {

/// Appends a capsule from a to b of the given width to the scene; silently skips when full.
void AddSegment(mjvScene& scene, const Vec3& a, const Vec3& b, const std::array<float, 4>& rgba,
                double width_m);

/// Appends a small sphere at p.
void AddMarker(mjvScene& scene, const Vec3& p, const std::array<float, 4>& rgba, double radius_m);

}  // namespace restock
