// `restock batch`: its subcommands' options, for batch/batch_commands.h, which does the work.
#include <memory>

#include "batch/batch_commands.h"
#include "cli/verbs.h"

namespace restock {
namespace {

void AddBatchRun(CLI::App* batch) {
  auto o = std::make_shared<BatchRunOptions>();
  auto* run = batch->add_subcommand("run", "Run a batch of jobs, each in its own process, into DIR/store.sqlite; on an "
                                           "existing DIR, resume it (finished jobs are never run again)");
  run->add_option("--jobs-file", o->jobs_file, "YAML jobs file (docs/batches.md)")->check(CLI::ExistingFile);
  run->add_option("--verb", o->spec.verb, "The verb of every job: run | recognize | plan | probe")
      ->check(CLI::IsMember({"run", "recognize", "plan", "probe"}));
  run->add_option("--scenario", o->spec.scenarios, "Scenario YAML files (each runs every seed)")
      ->check(CLI::ExistingFile);
  run->add_option("--seeds", o->seeds, "Seed range A:B (inclusive) or one seed");
  run->add_option("--targets", o->targets, "Targets, comma-separated: run takes the list; recognize and plan run one "
                                           "job per target");
  run->add_option("--option", o->options, "A verb option for every job, KEY=VALUE (e.g. planner=RRTConnect, "
                                          "no-reactive=true); repeatable");
  run->add_option("--workers", o->workers, "Jobs at once (default 1)")->check(CLI::Range(1, 1024));
  run->add_option("--timeout-s", o->timeout_s, "Wall-time limit of a job; a job over it is killed and recorded as "
                                               "timeout (default: none)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--threads-per-job", o->threads_per_job, "OpenMP threads of each job (default: hardware threads / "
                                                           "workers); results do not depend on it")
      ->check(CLI::Range(1, 256));
  run->add_option("--memory-limit-mb", o->memory_limit_mb, "Address-space limit of each job (default: none); a job "
                                                           "over it fails alone")
      ->check(CLI::Range(size_t{64}, size_t{1} << 30));
  run->add_flag("--slurm", o->slurm, "Submit the jobs as a Slurm array job (sbatch) instead of running them here; "
                                     "each task fills its own store under DIR/shards/");
  run->add_option("--partition", o->partition, "With --slurm: the partition (default: the cluster's)");
  run->add_option("--array-size", o->array_size, "With --slurm: array tasks, each running every K-th job (default 4)")
      ->check(CLI::Range(1, 100000));
  run->add_flag("--wait", o->wait, "With --slurm: wait for the array job to end, then merge its shards");
  run->add_option("--shard", o->shard, "I/K: run as array task I of K, the jobs at places I modulo K of DIR/jobs.json "
                                       "into DIR/shards/I (what the sbatch script runs)");
  run->add_option("--progress-interval-s", o->progress_interval_s, "Seconds between progress lines when stdout is "
                                                                   "not a terminal (default 30)")
      ->check(CLI::PositiveNumber);
  run->add_option("--out", o->out, "The batch folder: store.sqlite and jobs/ID/ of each job")->required();
  run->callback([o] { RunBatch(*o); });
}

}  // namespace

void AddBatchVerb(CLI::App& app) {
  auto* batch = app.add_subcommand("batch", "Headless scenario batches: run, resume, status, export, merge");
  batch->require_subcommand(1);
  AddBatchRun(batch);

  auto status_dir = std::make_shared<std::string>();
  auto* status = batch->add_subcommand("status", "Finished jobs, failures and success rates per group of a batch");
  status->add_option("DIR", *status_dir, "The batch folder")->required();
  status->callback([status_dir] { PrintBatchStatus(*status_dir); });

  struct ExportOptions { std::string dir, output; bool csv = false, jsonl = false; };
  auto e = std::make_shared<ExportOptions>();
  auto* exp = batch->add_subcommand("export", "A batch's trials as one flat table (one row per trial)");
  exp->add_option("DIR", e->dir, "The batch folder")->required();
  exp->add_flag("--csv", e->csv, "CSV with a header (metrics as metric_NAME columns)");
  exp->add_flag("--jsonl", e->jsonl, "JSON lines (metrics nested)");
  exp->add_option("--output", e->output, "File to write (default: stdout)");
  exp->callback([e] { ExportBatch(e->dir, e->csv, e->jsonl, e->output); });

  auto merge_dir = std::make_shared<std::string>();
  auto* merge = batch->add_subcommand("merge", "Fold the shard stores of a Slurm batch (DIR/shards/*) into DIR's store; "
                                               "safe to repeat");
  merge->add_option("DIR", *merge_dir, "The batch folder")->required();
  merge->callback([merge_dir] { MergeBatch(*merge_dir); });
}

}  // namespace restock
