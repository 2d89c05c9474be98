// The exact gate of a fixed-seed batch: every trial's outcome (success, or its cause) committed in
// a file (bench/baselines/ci_outcomes.json), and any change fails, naming the trial. A batch of
// fixed seeds is deterministic (its budgets are counted in work), so a single changed outcome is
// a change of behaviour, where a statistical test on a handful of trials could never fire.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch/result_store.h"

namespace restock {

/// Trial identity -> outcome: "plan default s1 E" -> "success", "run default s7 video-fps=0 E" ->
/// "no_plan". The identity is the verb, the scenario's stem, the seed, the job's options (sorted,
/// but its target list) and the trial's target, so a file made on one machine compares on another.
using TrialOutcomes = std::map<std::string, std::string>;

/// Every trial of `jobs`; a job that ended without a result gives its status as the outcome.
TrialOutcomes OutcomesOf(const std::vector<JobRow>& jobs);

/// The committed form, with the command that made it and the version it was made with.
nlohmann::json OutcomesJson(const TrialOutcomes& outcomes, const std::string& command, const std::string& version);

/// Reads an outcomes file; throws RestockError naming the file and the field when it is malformed.
TrialOutcomes LoadOutcomes(const std::string& path);

/// One trial whose outcome is not the committed one. `expected` empty: not in the file; `got`
/// empty: not in the batch.
struct OutcomeChange {
  std::string trial, expected, got;
};

/// Every difference between the committed outcomes and the batch's, in trial order.
std::vector<OutcomeChange> CompareOutcomes(const TrialOutcomes& expected, const TrialOutcomes& got);

}  // namespace restock
