// Where the physics step spends its time: MuJoCo's own stage timers (mjData::timer, which it fills
// only while the mjcb_time clock is installed) and the load the step solves (contacts, constraint
// rows, solver iterations), for bench_world's profile.
#pragma once

#include <string>
#include <vector>

#include "sim/world/world.h"

namespace restock {

/// One stage of mj_step as MuJoCo times it.
struct StepStage {
  std::string name;     // MuJoCo's timer name (mjTIMERSTRING)
  double us_per_step = 0;
};

/// The profile of the steps taken while a StepProfiler was alive.
struct StepProfile {
  int steps = 0;
  std::vector<StepStage> stages;  // step, forward, position, ..., in MuJoCo's order
  double contacts = 0, constraint_rows = 0, solver_iterations = 0;  // means over the samples
};

/// Installs MuJoCo's timer clock (a process-wide callback: one profiler at a time) and zeroes the
/// world's timers; removes the clock when destroyed.
class StepProfiler {
 public:
  explicit StepProfiler(World& world);
  ~StepProfiler();
  StepProfiler(const StepProfiler&) = delete;
  StepProfiler& operator=(const StepProfiler&) = delete;

  /// Records the load of the step just taken.
  void Sample();
  StepProfile Read() const;

 private:
  World& world_;
  int samples_ = 0;
  double contacts_ = 0, rows_ = 0, iterations_ = 0;
};

}  // namespace restock
