// Domain randomisation: the `randomization:` block of a scenario, and the per-run draw
// applied when the world is built. The robot's knowledge (the catalog, the nominal camera poses)
// is left alone: only the world differs from what the robot believes.
#pragma once

#include "core/common/yaml_fields.h"
#include "sim/scenario/scenario.h"

namespace restock {

/// Reads a `randomization:` block; an inverted or out-of-range range throws naming the field.
RandomizationConfig ReadRandomization(const Field& f);

/// Draws the run's values from the scenario's seed and applies them to the placed scenario:
/// product physics, pad friction, depth noise and dropout, the tray camera's mount, lighting, the
/// arm's start and the shelf stock; records them in `scenario.drawn`. Each quantity has its own
/// random stream, so a scene with other products draws the same camera and pads. Called once by
/// World::Build after PlaceProducts; a no-op when nothing is randomised.
void ApplyRandomization(Scenario& scenario, const FixtureLayout& layout);

}  // namespace restock
