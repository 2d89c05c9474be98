// What a soft sensorized fingertip pad measures: the contact wrench in its own frame and a taxel
// pressure map, from MuJoCo's contact forces on the pad geom.
#pragma once

#include <mujoco/mujoco.h>

#include "core/backend/robot_backend.h"

namespace restock {

/// The taxel grid laid over the pad face (x along the finger, y across it).
struct TaxelGrid {
  int rows = 5, cols = 5;
  double pitch_m = 0.005;  // 5 x 5 taxels over the 25 x 25 mm pad face
};

/// Sums every contact on `pad_geom` into the wrench the object applies to the pad, expressed in the
/// pad site's frame, and spreads each contact's normal force over the taxels.
PadReading ReadPad(const mjModel* m, const mjData* d, int pad_geom, int pad_site,
                   const TaxelGrid& grid);

}  // namespace restock
