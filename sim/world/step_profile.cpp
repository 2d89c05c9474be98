#include "sim/world/step_profile.h"

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace restock {
namespace {

// MuJoCo's timers take milliseconds from this clock.
mjtNum SteadyMilliseconds() {
  return std::chrono::duration<mjtNum, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

StepProfiler::StepProfiler(World& world) : world_(world) {
  if (mjcb_time) throw std::logic_error("StepProfiler: MuJoCo's timer clock is already installed");
  mjcb_time = &SteadyMilliseconds;
  std::memset(world_.data()->timer, 0, sizeof(world_.data()->timer));
}

StepProfiler::~StepProfiler() { mjcb_time = nullptr; }

void StepProfiler::Sample() {
  const mjData* d = world_.data();
  ++samples_;
  contacts_ += d->ncon;
  rows_ += d->nefc;
  iterations_ += d->solver_iter;
}

StepProfile StepProfiler::Read() const {
  const mjData* d = world_.data();
  StepProfile p;
  p.steps = d->timer[mjTIMER_STEP].number;
  for (int t = 0; t < mjNTIMER; ++t) {
    if (t == mjTIMER_INVERSE) continue;  // not part of a step
    p.stages.push_back({mjTIMERSTRING[t], p.steps ? 1000.0 * d->timer[t].duration / p.steps : 0.0});
  }
  if (samples_) {
    p.contacts = contacts_ / samples_;
    p.constraint_rows = rows_ / samples_;
    p.solver_iterations = iterations_ / samples_;
  }
  return p;
}

}  // namespace restock
