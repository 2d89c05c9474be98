// A planning problem with no solution whose every validity check takes a known time, shared by
// the planners' budget tests: a planner can only stop on its budget, and how far past it it
// stops is measured in checks.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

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

// Loads every core of the machine with busy threads while it lives: a machine slowed down, for the
// tests that a budget counted in work gives the same outcome whatever the machine's speed.
class CpuHog {
 public:
  explicit CpuHog(unsigned threads_per_core = 2) {
    const unsigned n = threads_per_core * std::max(1u, std::thread::hardware_concurrency());
    for (unsigned k = 0; k < n; ++k)
      threads_.emplace_back([this] {
        volatile double x = 1;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
  }
  ~CpuHog() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  CpuHog(const CpuHog&) = delete;
  CpuHog& operator=(const CpuHog&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace restock::testing
