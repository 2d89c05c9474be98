// The `restock batch` subcommands' work (batch/): run (and resume) jobs in child processes into a
// SQLite store, locally or as a Slurm array; show a batch's status; export its trials; merge the
// shard stores of a Slurm batch.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "batch/job.h"

namespace restock {

/// What `restock batch run` parses.
struct BatchRunOptions {
  std::string jobs_file;
  BatchSpec spec;
  std::string seeds;
  std::string targets;
  std::vector<std::string> options;  // KEY=VALUE
  int workers = 1;
  double timeout_s = 0;
  int threads_per_job = 0;
  size_t memory_limit_mb = 0;
  std::string shard;  // "I/K"
  bool slurm = false, wait = false;
  std::string partition;
  int array_size = 4;
  double progress_interval_s = 30;
  std::string out;
};

/// Runs the batch the options define (or resumes the one in --out): the jobs that are not finished,
/// on this machine or submitted to Slurm. Throws RestockError on a bad option or another batch
/// in --out.
void RunBatch(BatchRunOptions options);

/// "I/K" as {I, K}; throws RestockError naming the text unless 0 <= I < K.
std::pair<int, int> ParseShard(const std::string& text);

/// The status table: finished jobs by status, success per group with its Wilson interval, failed jobs.
void PrintBatchStatus(const std::string& dir);

/// The trials of `dir` as CSV or JSON lines (exactly one of them) to `output`, or stdout when empty.
void ExportBatch(const std::string& dir, bool csv, bool jsonl, const std::string& output);

/// Folds the shard stores of `dir` into its store and prints what was added.
void MergeBatch(const std::string& dir);

}  // namespace restock
