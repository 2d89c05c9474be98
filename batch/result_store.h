// The batch store: one SQLite database (WAL mode) per batch folder, `DIR/store.sqlite`. A job's
// row and its trials' rows are written in one transaction when the job ends, so a batch killed at
// any moment keeps every finished result and a resumed one runs only what is missing.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch/job.h"

struct sqlite3;

namespace restock {

/// One judged unit of a job (a target of `run`, the target of `recognize` or `plan`, a probe), with
/// the fields results are grouped by. A job that ended without a result has one failed trial
/// whose cause is the job's status (crashed, timeout, error).
struct TrialRow {
  std::string target, planner, controller, method;
  bool success = false;
  std::string cause;           // "" on success
  double wall_s = 0;           // the trial's own wall time (the job's when it has no finer one)
  std::string metrics = "{}";  // JSON object of numbers the verb reported
};

/// How a job's process ended.
enum class JobStatus { kDone, kError, kCrashed, kTimeout };
const char* ToString(JobStatus s);
JobStatus JobStatusFromString(const std::string& s);

/// A finished job: its inputs, how its process ended, its trials, where and when it ran.
struct JobRow {
  Job job;
  std::string key, id;
  size_t ordinal = 0;
  JobStatus status = JobStatus::kDone;
  int exit_code = 0, signal = 0;
  std::string stderr_tail;
  std::string out_dir;          // relative to the batch folder
  std::string thumbnail;        // a picture of the job, relative to the batch folder ("" if none)
  double started_at = 0, finished_at = 0, wall_s = 0;  // Unix seconds, and their difference
  std::string host, version;
  int shard = -1;               // the Slurm array task that ran it (-1: a local batch)
  std::vector<TrialRow> trials;
};

/// The store of one batch folder. Owns its SQLite connection; one writer (the batch process),
/// any number of readers (status, export, report) at the same time.
class ResultStore {
 public:
  /// Opens `DIR/store.sqlite`, creating it (and DIR) when `create` is set; throws RestockError
  /// naming the file when it cannot, or when it is not a restock store of this schema.
  static ResultStore Open(const std::string& dir, bool create);
  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  /// The batch's job list, stored once at creation: a resumed batch or a shard reads it back.
  std::optional<std::vector<Job>> Jobs() const;
  void SetJobs(const std::vector<Job>& jobs);

  /// A free-form setting of the batch (e.g. the Slurm array size).
  std::optional<std::string> Meta(const std::string& key) const;
  void SetMeta(const std::string& key, const std::string& value);

  /// Records a finished job and its trials atomically. A key already stored is an error: no job
  /// is ever recorded twice.
  void Insert(const JobRow& row);
  /// Records it unless its key is stored already; returns whether it was new (merging shards).
  bool InsertIfNew(const JobRow& row);

  std::vector<std::string> FinishedKeys() const;
  std::vector<JobRow> AllJobs() const;  // ordered by ordinal, each with its trials
  size_t JobCount() const;

  const std::string& path() const { return path_; }

 private:
  ResultStore() = default;
  void Exec(const std::string& sql) const;
  bool InsertRow(const JobRow& row, bool ignore_existing);

  struct Closer { void operator()(sqlite3* db) const; };
  std::unique_ptr<sqlite3, Closer> db_;
  std::string path_;
};

/// The store file of a batch folder.
std::string StorePath(const std::string& dir);

}  // namespace restock
