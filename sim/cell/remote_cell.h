// A cell over its links (`restock serve`, or a robot) for code that judges from a twin of its
// world: connect to it, and bring the twin to the cell's tick. `run` and `plan` both use these.
#pragma once

#include <memory>
#include <string>

#include "core/backend/remote_backend.h"
#include "core/common/expected.h"
#include "sim/world/world.h"

namespace restock {

/// The cell at `url` (remote://...) for code that keeps `twin`, a World of the same scenario.
/// Throws RestockError naming the backend: a bad URL, a scenario whose faults act in this process
/// (inject them on the link instead), a cell that does not answer.
std::unique_ptr<RemoteBackend> ConnectRemoteCell(const std::string& url, const World& twin);

/// Brings `twin` to the cell's current tick from its SIM_STATE (sim/cell/truth_snapshot.h). kNotFound
/// when none came within two cycles, as from a real cell; other errors name the backend and why
/// the twin does not fit.
Status SyncTwin(RemoteBackend& cell, World& twin, const std::string& url);

}  // namespace restock
