#include "batch/batch_commands.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "batch/build_info.h"
#include "batch/comparison_statistics.h"
#include "batch/job_runner.h"
#include "batch/progress_display.h"
#include "batch/result_store.h"
#include "batch/slurm_array.h"
#include "batch/store_export.h"
#include "batch/trial_groups.h"
#include "core/common/expected.h"
#include "core/common/number_text.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

// The running binary: each job is this program run again with the job's verb.
std::string SelfBinary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) ThrowInvalid("batch: cannot find the restock binary (/proc/self/exe): " + ec.message());
  return self.string();
}

}  // namespace

std::pair<int, int> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  int i = -1, k = 0;
  try {
    if (slash != std::string::npos) {
      i = std::stoi(text.substr(0, slash));
      k = std::stoi(text.substr(slash + 1));
    }
  } catch (const std::exception&) {
  }
  if (k < 1 || i < 0 || i >= k) ThrowInvalid("batch: --shard '" + text + "' is not I/K with 0 <= I < K");
  return {i, k};
}

namespace {

std::vector<Job> RequestedJobs(BatchRunOptions& o) {
  if (!o.jobs_file.empty()) {
    if (!o.spec.verb.empty()) ThrowInvalid("batch: give --jobs-file or --verb, not both");
    return LoadJobsFile(o.jobs_file);
  }
  if (o.spec.verb.empty()) return {};
  if (o.seeds.empty()) ThrowInvalid("batch: --verb needs --seeds A:B");
  std::tie(o.spec.first_seed, o.spec.last_seed) = ParseSeedRange(o.seeds);
  o.spec.targets = SplitCommaList(o.targets);
  for (const std::string& kv : o.options) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) ThrowInvalid("batch: --option '" + kv + "' is not KEY=VALUE");
    o.spec.options[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return ExpandBatch(o.spec);
}

// The command that defines the batch, as a baseline records it.
std::string BatchCommand(const BatchRunOptions& o) {
  std::string c = "restock batch run";
  if (!o.jobs_file.empty()) c += " --jobs-file " + o.jobs_file;
  if (!o.spec.verb.empty()) {
    c += " --verb " + o.spec.verb;
    for (const auto& s : o.spec.scenarios) c += " --scenario " + s;
    c += " --seeds " + o.seeds;
    if (!o.targets.empty()) c += " --targets " + o.targets;
    for (const auto& kv : o.options) c += " --option " + kv;
  }
  return c + " --out " + o.out;
}

// The jobs this batch folder runs: those it was started with; new ones only for a new folder.
std::vector<Job> BatchJobs(ResultStore& store, const std::vector<Job>& requested, const std::string& dir,
                           const std::string& command) {
  const auto stored = store.Jobs();
  if (stored) {
    if (!requested.empty() && JobsToJson(requested) != JobsToJson(*stored))
      ThrowInvalid("batch: '" + dir + "' holds another batch (" + std::to_string(stored->size()) +
                   " jobs); resume it with `restock batch run --out " + dir + "` alone, or use a new --out");
    return *stored;
  }
  if (requested.empty())
    ThrowInvalid("batch: '" + dir + "' holds no batch yet: give --jobs-file or --verb, --scenario and --seeds");
  store.SetJobs(requested);
  store.SetMeta("command", command);
  return requested;
}

// Runs the jobs of `jobs` that `store` lacks (those at places `shard` modulo `shards`, when sharded).
void RunMissing(const BatchRunOptions& o, const std::vector<Job>& jobs, ResultStore& store, const std::string& dir,
                int shard, int shards) {
  const std::vector<std::string> keys = store.FinishedKeys();
  const std::set<std::string> finished(keys.begin(), keys.end());
  std::vector<PendingJob> pending;
  size_t mine = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (shard >= 0 && static_cast<int>(i % shards) != shard) continue;
    ++mine;
    if (!finished.count(JobKey(jobs[i]))) pending.push_back({i, jobs[i]});
  }
  RunnerOptions ro;
  ro.binary = SelfBinary();
  ro.batch_dir = fs::absolute(dir).string();
  ro.workers = o.workers;
  ro.timeout_s = o.timeout_s;
  ro.threads_per_job = o.threads_per_job;
  ro.memory_limit_mb = o.memory_limit_mb;
  ro.shard = shard;
  ro.host = HostName();
  ro.version = RestockVersion();
  std::cout << "batch: " << mine << " jobs in " << dir << (shard >= 0 ? " (shard " + o.shard + ")" : "") << ", "
            << mine - pending.size() << " finished before, " << pending.size() << " to run on " << o.workers
            << " workers; " << MachineLine() << "\n" << std::flush;
  ProgressDisplay display(std::cout, isatty(STDOUT_FILENO), o.progress_interval_s, mine - pending.size(), mine);
  RunnerProgress last;
  RunJobs(pending, ro, store, [&](const RunnerProgress& p) {
    display.Update(p);
    last = p;
  });
  display.Finish(last);
  std::cout << "batch: store " << store.path() << "; `restock batch status " << dir << "` for the results\n";
}

void PrintMerge(const std::string& dir, const MergeSummary& m) {
  const ResultStore store = ResultStore::Open(dir, false);
  std::cout << "batch merge: " << m.added << " new jobs from " << m.shards << " shards (" << m.already
            << " merged before); " << store.JobCount() << " of " << store.Jobs()->size() << " jobs finished in "
            << store.path() << "\n";
}

// The same jobs as a Slurm array job; each task fills its own shard store (batch/slurm_array.h).
void SubmitToSlurm(const BatchRunOptions& o, const std::vector<Job>& jobs, ResultStore& store) {
  const std::string k = std::to_string(o.array_size);
  if (const auto before = store.Meta("slurm_array_size"); before && *before != k)
    ThrowInvalid("batch: '" + o.out + "' was submitted as " + *before + " array tasks; resume it with --array-size " +
                 *before + " (the shards are fixed by it)");
  store.SetMeta("slurm_array_size", k);
  {
    std::ofstream f(JobsJsonPath(o.out));
    f << JobsToJson(jobs);
    if (!f) ThrowInvalid("batch: cannot write '" + JobsJsonPath(o.out) + "'");
  }
  SlurmArrayOptions so;
  so.binary = SelfBinary();
  so.batch_dir = fs::absolute(o.out).lexically_normal().string();
  so.array_size = o.array_size;
  so.partition = o.partition;
  so.workers = o.workers;
  so.threads_per_job = o.threads_per_job > 0 ? o.threads_per_job : 1;
  so.timeout_s = o.timeout_s;
  so.memory_limit_mb = o.memory_limit_mb;
  fs::create_directories(fs::path(o.out) / "slurm");
  const std::string script = (fs::path(o.out) / "slurm" / "batch.sbatch").string();
  std::ofstream(script) << SbatchScript(so);
  const std::string id = SubmitArray(script, o.wait);
  store.SetMeta("slurm_job_ids", store.Meta("slurm_job_ids").value_or("") + id + " ");
  std::cout << "batch: submitted Slurm array job " << id << " (" << o.array_size << " tasks, " << jobs.size()
            << " jobs; script " << script << ")\n";
  if (o.wait) PrintMerge(o.out, MergeShards(o.out));
  else std::cout << "batch: when it has ended, `restock batch merge " << o.out << "` gathers the shards\n";
}

}  // namespace

void RunBatch(BatchRunOptions o) {
  if (!o.shard.empty()) {
    // An array task: the job list from DIR/jobs.json, results into its own store DIR/shards/I.
    if (!o.jobs_file.empty() || !o.spec.verb.empty()) ThrowInvalid("batch: --shard reads the jobs of --out's batch");
    const auto [shard, shards] = ParseShard(o.shard);
    std::ifstream in(JobsJsonPath(o.out));
    if (!in) ThrowInvalid("batch: --shard needs '" + JobsJsonPath(o.out) + "', written when the batch was submitted");
    const std::vector<Job> jobs = JobsFromJson(std::string(std::istreambuf_iterator<char>(in), {}), JobsJsonPath(o.out));
    const std::string dir = ShardDir(o.out, shard);
    ResultStore store = ResultStore::Open(dir, true);
    if (!store.Jobs()) store.SetJobs(jobs);
    return RunMissing(o, jobs, store, dir, shard, shards);
  }
  const std::vector<Job> requested = RequestedJobs(o);
  ResultStore store = ResultStore::Open(o.out, true);
  const std::vector<Job> jobs = BatchJobs(store, requested, o.out, BatchCommand(o));
  if (o.slurm) return SubmitToSlurm(o, jobs, store);
  RunMissing(o, jobs, store, o.out, -1, 1);
}

// The status table: finished jobs by status, success per group with its Wilson interval.
void PrintBatchStatus(const std::string& dir) {
  const ResultStore store = ResultStore::Open(dir, false);
  const std::vector<JobRow> rows = store.AllJobs();
  const auto jobs = store.Jobs();
  const size_t total = jobs ? jobs->size() : rows.size();
  std::map<std::string, int> by_status;
  for (const JobRow& r : rows) ++by_status[ToString(r.status)];
  std::cout << "batch " << dir << ": " << rows.size() << " of " << total << " jobs finished";
  for (const auto& [s, n] : by_status) std::cout << ", " << n << " " << s;
  std::cout << "\n";
  if (rows.size() < total)
    std::cout << total - rows.size() << " not run yet: `restock batch run --out " << dir << "` resumes\n";
  const std::vector<GroupCounts> groups = GroupTrials(rows);
  int width = 8;
  for (const GroupCounts& g : groups) width = std::max(width, static_cast<int>(GroupLabel(g.key).size()) + 2);
  std::cout << "\n" << std::left << std::setw(width) << "group" << std::right << std::setw(8) << "trials" << std::setw(10)
            << "success" << std::setw(18) << "95% CI (Wilson)" << "  failure causes\n";
  for (const GroupCounts& g : groups) {
    const Interval ci = WilsonInterval(g.successes, g.trials);
    std::ostringstream rate, interval, causes;
    rate << std::fixed << std::setprecision(1) << 100.0 * g.successes / g.trials << "%";
    interval << std::fixed << std::setprecision(1) << 100 * ci.lo << "-" << 100 * ci.hi << "%";
    for (const auto& [c, n] : g.causes) causes << (causes.tellp() > 0 ? ", " : "") << c << " " << n;
    std::cout << std::left << std::setw(width) << GroupLabel(g.key) << std::right << std::setw(8) << g.trials
              << std::setw(10) << rate.str() << std::setw(18) << interval.str() << "  " << causes.str() << "\n";
  }
  for (const JobRow& r : rows)
    if (r.status != JobStatus::kDone) {
      std::string tail = r.stderr_tail.substr(r.stderr_tail.size() > 200 ? r.stderr_tail.size() - 200 : 0);
      std::replace(tail.begin(), tail.end(), '\n', ' ');
      std::cout << r.id << ": " << ToString(r.status) << " (exit " << r.exit_code << ", signal " << r.signal
                << "): " << tail << "\n";
    }
}

void ExportBatch(const std::string& dir, bool csv, bool jsonl, const std::string& output) {
  if (csv == jsonl) ThrowInvalid("batch export: give exactly one of --csv and --jsonl");
  const std::vector<JobRow> rows = ResultStore::Open(dir, false).AllJobs();
  std::ofstream file;
  if (!output.empty()) {
    file.open(output);
    if (!file) ThrowInvalid("batch export: cannot write '" + output + "'");
  }
  std::ostream& out = output.empty() ? std::cout : file;
  if (csv) ExportCsv(rows, out);
  else ExportJsonl(rows, out);
}

void MergeBatch(const std::string& dir) { PrintMerge(dir, MergeShards(dir)); }

}  // namespace restock
