// Calibrating a scenario's camera in the simulator (paper, section 2.1): a calibration scene with
// the same camera and only the reference box on the tray, the core's estimate, and its error
// against the simulator's true camera pose (ground truth, for the report only).
#pragma once

#include "core/perception/calibration.h"
#include "sim/sensors/gl_context.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world_builder.h"

namespace restock {

struct SceneCalibration {
  Pose X_BC;                // the estimate the pipeline uses
  Pose X_BC_nominal;        // what the robot was told
  double trans_error_m = 0, rot_error_deg = 0;  // estimate against the true pose
};

/// Calibrates camera `camera_index` of `scenario` with reference box G of set 2 standing at
/// (0.55, 0.05) m, yaw 35 deg, on the tray. Throws RestockError when the box is not found.
SceneCalibration CalibrateScenarioCamera(const Scenario& scenario, int camera_index, const WorldPaths& paths,
                                         GlContext& gl);

}  // namespace restock
