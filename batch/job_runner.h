// Runs a batch's jobs, each as its own child process (`restock VERB ...`), up to N at once, and
// records each in the store the moment it ends. A crash, an abort, an out-of-memory kill or a
// timeout becomes a recorded failure with its signal, exit code and stderr tail; the batch goes on.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "batch/job.h"
#include "batch/result_store.h"

namespace restock {

/// How the jobs run.
struct RunnerOptions {
  std::string binary;           // the restock executable the jobs run
  std::string batch_dir;        // jobs write into batch_dir/jobs/ID/
  int workers = 1;              // jobs at once
  double timeout_s = 0;         // a job's wall-time limit (0: none)
  int threads_per_job = 0;      // OMP_NUM_THREADS of each job (0: hardware threads / workers, at least 1)
  size_t memory_limit_mb = 0;   // each job's address-space limit (0: none)
  int shard = -1;               // recorded with each row (a Slurm array task)
  std::string host, version;    // recorded with each row
};

/// A job still to run, with its place in the batch.
struct PendingJob {
  size_t ordinal = 0;
  Job job;
};

/// What the progress display is told as jobs start and end.
struct RunnerProgress {
  size_t done = 0, failed = 0, running = 0, total = 0;  // total: this run's jobs
};

/// Runs `pending`, inserting each finished job into `store`. `on_change` is called after every
/// start and end (and every second meanwhile). Returns when all have ended.
void RunJobs(const std::vector<PendingJob>& pending, const RunnerOptions& options, ResultStore& store,
             const std::function<void(const RunnerProgress&)>& on_change);

/// The last `bytes` of a file ("" if it cannot be read).
std::string FileTail(const std::string& path, size_t bytes);

}  // namespace restock
