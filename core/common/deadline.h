// A wall-time limit shared by the stages of one call (OMPL's PlannerTerminationCondition, without
// OMPL): the planners, their starting paths and their smoothing all stop at the same instant.
#pragma once

#include <algorithm>
#include <chrono>
#include <limits>

namespace restock {

/// An instant of steady time after which work stops; a default-made one never passes.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  Deadline() = default;
  /// `seconds` from now; zero means no limit. Precondition: seconds finite and >= 0 (callers
  /// check their option and name it).
  static Deadline In(double seconds) {
    Deadline d;
    if (seconds > 0) {
      d.limited_ = true;
      d.at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    }
    return d;
  }
  bool limited() const { return limited_; }
  bool Passed() const { return limited_ && Clock::now() >= at_; }
  /// Seconds left (at least 0); infinity without a limit.
  double RemainingS() const {
    if (!limited_) return std::numeric_limits<double>::infinity();
    return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
  }

 private:
  bool limited_ = false;
  Clock::time_point at_{};
};

}  // namespace restock
