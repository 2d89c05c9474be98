// The planner's collision world for a simulated scene: the arm's chain and collision shapes and the
// static fixtures, all read from the compiled model, so the planner sees the geometry the physics
// uses. Products are not fixtures: the planner learns them from the workspace camera (OctoMap).
#pragma once

#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "sim/world.h"

namespace restock {

/// The robot's chain from `base_link` to `tcp` with `tool0` and `prox1`..`prox4` (the frames the
/// planner and the reactive controller use).
Expected<SerialChain> ArmChain(const World& world);

/// Every collision geom fixed to the world body (tray, shelf, pedestal) as a base-frame shape; the
/// floor plane becomes a 10 cm slab under it. Errors name a geom of an unsupported type.
Expected<std::vector<CollisionShape>> StaticFixtures(const World& world);

/// The collision world of the scene: the arm (at its configuration in `world` for the fingers)
/// and the static fixtures; no OctoMap yet.
Expected<CollisionWorld> SceneCollisionWorld(const World& world);

}  // namespace restock
