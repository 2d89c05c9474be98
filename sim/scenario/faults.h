// The `faults:` block of a scenario (docs/reliability.md, "Fault injection"): what may go wrong in
// a task run, read and checked here; sim/task/fault_injection.h fires them.
#pragma once

#include <string>
#include <vector>

#include "core/common/yaml_fields.h"
#include "sim/scenario/scenario.h"

namespace restock {

/// The phases a fault may fire in: before the capture, or one of the plan's executed phases.
const std::vector<std::string>& FaultPhases();

/// Reads a `faults:` list; unknown kinds, sensors, phases or cameras throw naming the field.
std::vector<FaultSpec> ReadFaults(const Field& f, const std::vector<CameraConfig>& cameras);

}  // namespace restock
