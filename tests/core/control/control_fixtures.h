// Fixtures shared by the control tests: a small arm with proximity frames.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "core/kinematics/serial_chain.h"

namespace restock::testing {

/// The backend's 50 Hz control cycle (BackendInfo::command_period_s), as the control tests run it.
inline constexpr double kControlPeriod_s = 0.02;

// A planar 3R arm in the x-y plane (links 0.4, 0.3, 0.1 m) with four sensor frames on its last
// link, looking along +-x and +-y of that link (z of each frame is its viewing direction).
inline SerialChain PlanarArm() {
  SerialChain c;
  c.base = "base";
  const double len[3] = {0.0, 0.4, 0.3};
  for (int i = 0; i < 3; ++i) {
    ChainJoint j;
    j.name = "j" + std::to_string(i);
    j.X_PJ.translation() = Vec3(len[i], 0, 0);
    j.axis_J = Vec3::UnitZ();
    j.lower = -3;
    j.upper = 3;
    j.max_velocity = 2;
    c.joints.push_back(j);
  }
  const Vec3 dirs[4] = {-Vec3::UnitY(), Vec3::UnitY(), -Vec3::UnitX(), Vec3::UnitX()};
  for (int i = 0; i < 4; ++i) {
    ChainFrame f;
    f.name = "prox" + std::to_string(i + 1);
    f.joint = 2;
    f.X_JF.translation() = Vec3(0.1, 0, 0);
    f.X_JF.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dirs[i]).toRotationMatrix();
    c.frames.push_back(f);
  }
  return c;
}

}  // namespace restock::testing
