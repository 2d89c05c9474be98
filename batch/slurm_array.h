// Batches larger than one machine: the same jobs as a Slurm array job. Array task I of K runs
// the jobs whose place in the batch is I modulo K into its own store (DIR/shards/I), reading the
// job list from DIR/jobs.json; `restock batch merge` folds the shard stores into DIR's.
#pragma once

#include <string>
#include <vector>

#include "batch/job.h"

namespace restock {

/// What the array job asks of Slurm and of each task.
struct SlurmArrayOptions {
  std::string binary;           // restock, at a path every node sees
  std::string batch_dir;        // absolute, on the shared filesystem
  int array_size = 1;           // K
  std::string partition;        // "" : the cluster's default
  int workers = 1;              // jobs at once within a task
  int threads_per_job = 1;
  double timeout_s = 0;
  size_t memory_limit_mb = 0;
};

/// The sbatch script of the array job.
std::string SbatchScript(const SlurmArrayOptions& o);

/// The store folder of array task `shard`.
std::string ShardDir(const std::string& batch_dir, int shard);

/// The job list every task reads (written once, when the batch is submitted).
std::string JobsJsonPath(const std::string& batch_dir);

/// Runs `sbatch [--wait] SCRIPT` and returns Slurm's job id; throws RestockError with sbatch's
/// own message when it refuses.
std::string SubmitArray(const std::string& script_path, bool wait);

/// What a merge did.
struct MergeSummary {
  int shards = 0;
  size_t added = 0, already = 0;
};

/// Folds every shard store of `batch_dir` into its own store: each job once, its folders
/// re-rooted at the batch folder. A job found in two shards, or one the batch does not list, is
/// an error naming it.
MergeSummary MergeShards(const std::string& batch_dir);

}  // namespace restock
