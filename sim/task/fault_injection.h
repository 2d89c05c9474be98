// Fault injection for the task run: the injector that fires each fault of a scenario's `faults:`
// block (sim/scenario/faults.h) in its target's turn at its time, through the simulated hardware
// (MujocoBackend's fault hooks). Every fault must end in a controlled outcome with the cause the
// judge would give it; tests/sim/task/fault_injection_test.cpp runs each.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "sim/cell/mujoco_backend.h"
#include "sim/scenario/faults.h"

namespace restock {

/// A fault as it fired, for result.json.
struct FiredFault {
  std::string kind, target, phase;
  double at_s = 0;      // backend time
  std::string detail;   // what was done
};

/// Fires a scenario's faults during a task run. The random times are drawn from the seed, one
/// stream per fault, so adding a fault leaves the others' times alone.
class FaultInjector {
 public:
  FaultInjector(std::vector<FaultSpec> faults, uint64_t seed, std::string first_target);

  /// Before `target`'s capture: fires its `perceive` faults.
  void BeforePerceive(MujocoBackend& backend, const std::string& target);
  /// Once `target`'s plan is timed: the planned duration of each executed phase, for random times.
  void PlanTimed(const std::string& target, const std::vector<std::string>& phases, const std::vector<double>& durations_s);
  /// After each executed cycle of `target` in `phase` at backend time `now_s`.
  void AfterCycle(MujocoBackend& backend, const std::string& target, const std::string& phase, double now_s,
                  int target_body);

  const std::vector<FiredFault>& fired() const { return fired_; }
  /// The faults that never fired (their turn or phase never came), described.
  std::vector<std::string> Unfired() const;

 private:
  void Fire(MujocoBackend& backend, size_t index, const std::string& phase, int target_body);
  std::vector<FaultSpec> faults_;
  std::vector<std::mt19937_64> streams_;
  std::vector<double> due_s_;        // into the phase; NaN until known
  std::vector<bool> done_;
  std::string first_target_;
  std::string current_target_, current_phase_;
  double phase_start_s_ = 0;
  std::vector<FiredFault> fired_;
};

}  // namespace restock
