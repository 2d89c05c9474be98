// Pictures of an executed plan, from the executor's per-cycle log: the grasp forces (paper,
// Figures 20-21), the proximity distances with their thresholds (Figure 22b) and planned against
// actual joints (Figure 23). Shared by the benchmarks and `restock run`.
#pragma once

#include <string>

#include "core/control/executor.h"
#include "core/viz/charts.h"

namespace restock {

/// Grasp force command, mean pad normal force, and the larger pad's tangential force and torsional
/// moment over the phases [first_phase, last_phase].
Image GraspForcePlot(const ExecutionResult& e, const std::string& title, int first_phase, int last_phase);

/// The four proximity distances from `first_phase` on, each with its d_m and d_M.
Image ProximityPlot(const ExecutionResult& e, const ReactiveMotionConfig& c, int first_phase);

/// Planned and measured first three joints from `first_phase` on, labelled with `joint_names`
/// ("joint 1".. where it has none).
Image TrackingPlot(const ExecutionResult& e, int first_phase, const std::vector<std::string>& joint_names = {});

}  // namespace restock
