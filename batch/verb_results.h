// What each verb a batch runs leaves in its output folder, read back as the store's trial rows:
// run's result.json (one trial per target), recognize's result.json (judged against ground
// truth), plan's plan.json, probe's result.json.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch/job.h"
#include "batch/result_store.h"

namespace restock {

/// One trial per target of a `run` result.json (also what `restock bench task` records per scene).
std::vector<TrialRow> RunResultTrials(const nlohmann::json& result);

/// The trials of a job whose process exited, read from its output folder, or nullopt when the verb
/// left no result there. A malformed result file throws RestockError naming it.
std::optional<std::vector<TrialRow>> ReadVerbTrials(const Job& job, const std::string& out_dir);

/// The failed trials recorded for a job that left no result: one per target it was given (or one
/// with no target), each with the job's status as its cause.
std::vector<TrialRow> FailedTrials(const Job& job, JobStatus status, double wall_s);

/// The picture that stands for the job in a report (relative to `out_dir`), "" if it made none.
std::string JobThumbnail(const Job& job, const std::string& out_dir);

}  // namespace restock
