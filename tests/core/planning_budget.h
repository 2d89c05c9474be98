// A planning problem with no solution whose every validity check takes a known time, shared by
// the planners' budget tests: a planner can only stop on its deadline, and how far past it it
// stops is measured in checks.
#pragma once

#include <chrono>
#include <thread>

#include "core/kinematics/serial_chain.h"

namespace restock::testing {

// Each check sleeps this long: far above the timer and scheduler noise the bound allows for.
inline constexpr double kSlowCheckS = 0.02;
// The scheduler's slack on a loaded 2-core machine: a sleeping thread may wake this late (ours).
inline constexpr double kWakeUpSlackS = 0.015;

// A point in the plane from (-0.8, 0) to (0.8, 0) behind a wall |x| < 0.2 that spans the whole
// space: no path exists.
struct WalledPlane {
  VecX start = Eigen::Vector2d(-0.8, 0.0), goal = Eigen::Vector2d(0.8, 0.0);
  VecX lower = Eigen::Vector2d(-1, -1), upper = Eigen::Vector2d(1, 1);
  // Its ends and limits, for any planner's problem struct.
  template <typename Problem>
  void SetEnds(Problem& p) const {
    p.start = start;
    p.goal = goal;
    p.lower = lower;
    p.upper = upper;
  }
  // Clearance to the wall, after a slow check.
  static double Clearance(const VecX& q) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kSlowCheckS));
    return std::fabs(q.x()) - 0.2;
  }
};

inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace restock::testing
