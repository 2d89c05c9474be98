// Regression benchmarks of success rates: a batch's groups against a committed baseline
// (bench/baselines/NAME.json, counts kept so later tests stay exact). Per group a one-sided
// Fisher exact test each way at alpha = 0.05, Holm-adjusted over the groups, with Newcombe's 95%
// interval for the difference; per-trial wall times by a one-sided Mann-Whitney rank test.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "batch/comparison_statistics.h"
#include "batch/trial_groups.h"

namespace restock {

/// A baseline: each group's counts and trial times, and how it was made.
struct Baseline {
  std::string command;  // the batch command that produced the counts
  std::string version;  // restock's version then
  std::string machine;
  std::vector<GroupCounts> groups;
};

nlohmann::json BaselineJson(const Baseline& b);
/// Reads a baseline file; throws RestockError naming the file and the field when it is malformed.
Baseline LoadBaseline(const std::string& path);

enum class Verdict { kRegression, kImprovement, kNoEvidence, kNotInBatch, kNotInBaseline };
const char* ToString(Verdict v);

/// One group's comparison.
struct RegressionRow {
  GroupKey key;
  int base_successes = 0, base_trials = 0, new_successes = 0, new_trials = 0;
  Interval difference;              // new rate - baseline rate, Newcombe's 95% interval
  double p_lower = 1, p_higher = 1;  // one-sided Fisher p-values, Holm-adjusted over the groups
  Verdict verdict = Verdict::kNoEvidence;
  // Times: medians and the rank test of "the new trials are slower", Holm-adjusted.
  double base_median_s = 0, new_median_s = 0, p_slower = 1;
  bool slower = false;
  // The smallest drop of the success rate (baseline - new) this group's sizes can flag, were it
  // the only group to move (Holm's first threshold, alpha over the groups compared); NaN when no
  // drop at all can be flagged at these sizes, not even to 0 successes.
  double smallest_flagged_drop = 0;
};

/// The smallest drop of the rate s_base/n_base a new sample of n_new trials can show with a
/// one-sided Fisher p-value below `threshold`: s_base/n_base - k/n_new for the largest such count
/// k of new successes; NaN when not even k = 0 gives one.
double SmallestFlaggedDrop(int s_base, int n_base, int n_new, double threshold);

struct RegressionReport {
  double alpha = 0.05;
  std::vector<RegressionRow> rows;
  bool any_regression = false, any_slowdown = false;
  int unflaggable = 0;  // groups compared whose sizes can flag no drop at all
};

/// Compares `current` with `baseline` group by group.
RegressionReport CompareWithBaseline(const Baseline& baseline, const std::vector<GroupCounts>& current,
                                     double alpha = 0.05);

/// The table `restock regress` prints.
void PrintRegression(const RegressionReport& r, std::ostream& out);

}  // namespace restock
