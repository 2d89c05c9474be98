// The served world's ground truth for a judge in another process (`restock run --backend
// remote://`): the whole physics state of the simulator's mjData at a tick, carried by the sensor
// link's SIM_STATE topic as opaque bytes, and applied to a twin World built from the same scenario
// and seed, so that the judge's code reads the twin as it would read the served world.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/expected.h"
#include "sim/world/world.h"

namespace restock {

/// time, qpos, qvel, act, ctrl, qacc_warmstart, qfrc_applied, xfrc_applied, mocap_pos and
/// mocap_quat, after a header with the scenario's seed and the model's sizes.
std::vector<uint8_t> EncodeTruth(const World& world);

/// Writes a state into `twin` and recomputes its derived quantities (poses, contacts, forces).
/// The error names the sizes or the seed when the twin is not the served scenario.
Status ApplyTruth(const std::vector<uint8_t>& bytes, World& twin);

}  // namespace restock
