// The wall clock of recorded timings (stage times, benchmark tables), never of outcomes: what a
// call may do is bounded in work by core/common/budget.h.
#pragma once

#include <chrono>

namespace restock {

using WallClock = std::chrono::steady_clock;

/// Seconds of wall time since `t0`.
inline double SecondsSince(WallClock::time_point t0) {
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

}  // namespace restock
