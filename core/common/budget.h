// How much work one call may do, shared by its stages (OMPL's PlannerTerminationCondition,
// without OMPL): the planners, their starting paths and their smoothing all stop at the same point.
// By default the limit is counted in work (collision queries), so a seed gives one answer on any
// machine; a wall-time limit is the option for measuring what a real-time system would do.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace restock {

/// A work limit (collision queries spent through Spend) and/or a wall-time limit; copies share one
/// count, so every stage holding a copy sees what the others spent. A default-made one never runs
/// out. Thread-safe: Spend and the reads may race, the count stays exact.
class Budget {
 public:
  using Clock = std::chrono::steady_clock;

  Budget() = default;
  /// At most `queries` collision queries; zero means no limit. Precondition: queries >= 0
  /// (callers check their option and name it).
  static Budget Queries(int64_t queries) {
    Budget b;
    if (queries > 0) b.max_queries_ = queries;
    return b;
  }
  /// `seconds` of wall time from now; zero means no limit. Precondition: seconds finite and >= 0.
  static Budget WallTime(double seconds) {
    Budget b;
    if (seconds > 0) {
      b.timed_ = true;
      b.wall_s_ = seconds;
      b.at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    }
    return b;
  }

  /// This budget with a work limit of `queries` too (its clock unchanged).
  Budget WithQueries(int64_t queries) const {
    Budget b = *this;
    b.max_queries_ = std::max<int64_t>(0, queries);
    return b;
  }
  /// Claims one query if the budget has one left (and its time is not up): true and counted, or
  /// false and nothing counted. Exact when threads race for the last queries.
  bool TrySpend() const {
    if (timed_ && Clock::now() >= at_) return false;
    int64_t n = spent_->load(std::memory_order_relaxed);
    do {
      if (max_queries_ > 0 && n >= max_queries_) return false;
    } while (!spent_->compare_exchange_weak(n, n + 1, std::memory_order_relaxed));
    return true;
  }
  /// Counts `queries` collision queries against the limit (and for the record, without one).
  void Spend(int64_t queries = 1) const { spent_->fetch_add(queries, std::memory_order_relaxed); }
  /// Collision queries spent so far by every holder of this budget.
  int64_t spent() const { return spent_->load(std::memory_order_relaxed); }
  bool limited() const { return timed_ || max_queries_ > 0; }
  bool timed() const { return timed_; }
  /// True once the work or the time is used up; no further query should be made.
  bool Exhausted() const {
    return (max_queries_ > 0 && spent() >= max_queries_) || (timed_ && Clock::now() >= at_);
  }
  /// Queries left (at least 0); the maximum int64 without a work limit.
  int64_t QueriesLeft() const {
    if (max_queries_ == 0) return std::numeric_limits<int64_t>::max();
    return std::max<int64_t>(0, max_queries_ - spent());
  }
  /// The limits as a user reads them: "40000 collision queries", "5 s wall time", both, or "no limit".
  std::string Describe() const {
    std::string d;
    if (max_queries_ > 0) d = std::to_string(max_queries_) + " collision queries";
    if (timed_) {
      std::string s = std::to_string(wall_s_);
      s.erase(s.find_last_not_of('0') + 1);
      if (!s.empty() && s.back() == '.') s.pop_back();
      d += (d.empty() ? "" : " or ") + s + " s wall time";
    }
    return d.empty() ? "no limit" : d;
  }
  /// Seconds left (at least 0); infinity without a time limit.
  double SecondsLeft() const {
    if (!timed_) return std::numeric_limits<double>::infinity();
    return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
  }

 private:
  int64_t max_queries_ = 0;  // 0: no work limit
  bool timed_ = false;
  double wall_s_ = 0;
  Clock::time_point at_{};
  std::shared_ptr<std::atomic<int64_t>> spent_ = std::make_shared<std::atomic<int64_t>>(0);
};

/// A budget as asked for in options and recorded in results: collision queries (the default kind,
/// the same outcome on any machine) or wall time (set by a user measuring a real-time system), or
/// both, whichever runs out first. The clock of a wall-time budget starts at Start().
struct BudgetSpec {
  int64_t queries = 0;  // > 0: at most this many collision queries per call
  double wall_s = 0;    // > 0: at most this many seconds per call

  /// The kind recorded in results: "collision_queries", "wall_time" or "collision_queries+wall_time".
  std::string Kind() const {
    if (queries > 0 && wall_s > 0) return "collision_queries+wall_time";
    return wall_s > 0 ? "wall_time" : "collision_queries";
  }
  /// A running budget of these limits, its clock started now.
  Budget Start() const {
    Budget b = wall_s > 0 ? Budget::WallTime(wall_s) : Budget();
    return queries > 0 ? b.WithQueries(queries) : b;
  }
  /// Empty when valid; else what is wrong, naming `what` (the option's name).
  std::string Problem(const std::string& what) const {
    if (queries < 0) return what + ": the number of collision queries must be >= 0, not " + std::to_string(queries);
    if (!(wall_s >= 0) || !std::isfinite(wall_s))
      return what + ": the wall time must be a finite number >= 0 s, not " + std::to_string(wall_s);
    if (queries == 0 && wall_s == 0) return what + ": give a number of collision queries or a wall time (both are 0)";
    return "";
  }
};

}  // namespace restock
