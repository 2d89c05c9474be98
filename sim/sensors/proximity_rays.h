// The four gripper proximity sensors (paper, Figure 19 and section 3.4) as rays cast from their
// sites along +z, seeing the world and the arm but not the gripper that carries them.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>

#include "core/backend/robot_backend.h"
#include "sim/scenario/scenario.h"

namespace restock {

/// Casts the four rays in `site_ids`; `noise_words` feed the Gaussian noise (2 per sensor).
ProximityReading CastProximityRays(const mjModel* m, const mjData* d,
                                   const std::array<int, 4>& site_ids,
                                   const ProximityConfig& config,
                                   const std::array<uint64_t, 8>& noise_words);

/// The distance a single ray from `site_id` travels before hitting a visible surface, or -1;
/// `hit_geom`, when given, receives the surface's geom (-1 for none).
double RayDistance(const mjModel* m, const mjData* d, int site_id, int* hit_geom = nullptr);

}  // namespace restock
