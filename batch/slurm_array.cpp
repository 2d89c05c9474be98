#include "batch/slurm_array.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "batch/result_store.h"
#include "core/common/expected.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

// Single-quoted for the shell.
std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string ShardDir(const std::string& batch_dir, int shard) {
  return (fs::path(batch_dir) / "shards" / std::to_string(shard)).string();
}

std::string JobsJsonPath(const std::string& batch_dir) { return (fs::path(batch_dir) / "jobs.json").string(); }

std::string SbatchScript(const SlurmArrayOptions& o) {
  if (o.array_size < 1) ThrowInvalid("batch: --array-size must be at least 1, got " + std::to_string(o.array_size));
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# restock batch: array task I of " << o.array_size << " runs the jobs at places I modulo "
    << o.array_size << " into " << o.batch_dir << "/shards/I (docs/batches.md)\n"
    << "#SBATCH --job-name=restock-batch\n"
    << "#SBATCH --array=0-" << o.array_size - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << o.workers * o.threads_per_job << "\n"
    << "#SBATCH --output=" << o.batch_dir << "/slurm/task-%a.log\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "set -euo pipefail\n"
    << "exec " << Quoted(o.binary) << " batch run --shard \"${SLURM_ARRAY_TASK_ID}/" << o.array_size << "\""
    << " --workers " << o.workers << " --threads-per-job " << o.threads_per_job;
  if (o.timeout_s > 0) s << " --timeout-s " << o.timeout_s;
  if (o.memory_limit_mb > 0) s << " --memory-limit-mb " << o.memory_limit_mb;
  s << " --out " << Quoted(o.batch_dir) << "\n";
  return s.str();
}

std::string SubmitArray(const std::string& script_path, bool wait) {
  const std::string cmd = "sbatch " + std::string(wait ? "--wait " : "") + Quoted(script_path) + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) ThrowInvalid("batch: cannot run sbatch");
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  std::smatch m;
  const bool submitted = std::regex_search(out, m, std::regex("Submitted batch job ([0-9]+)"));
  if (!submitted || (rc != 0 && !wait))
    throw RestockError(MakeError(ErrorCode::kUnavailable, "batch: `" + cmd + "` failed (exit " +
                                                              std::to_string(WEXITSTATUS(rc)) + "): " + out));
  return m[1].str();
}

MergeSummary MergeShards(const std::string& batch_dir) {
  ResultStore main = ResultStore::Open(batch_dir, false);
  const auto jobs = main.Jobs();
  if (!jobs) ThrowInvalid("batch merge: '" + batch_dir + "' holds no batch");
  std::set<std::string> listed;
  for (const Job& j : *jobs) listed.insert(JobKey(j));
  MergeSummary summary;
  std::map<std::string, int> shard_of;  // key -> the shard it came from, in this merge
  const fs::path shards = fs::path(batch_dir) / "shards";
  if (!fs::is_directory(shards)) ThrowInvalid("batch merge: '" + batch_dir + "' has no shards/ folder");
  std::vector<int> ids;
  for (const auto& e : fs::directory_iterator(shards))
    if (e.is_directory() && fs::is_regular_file(e.path() / "store.sqlite")) ids.push_back(std::stoi(e.path().filename()));
  std::sort(ids.begin(), ids.end());
  for (int id : ids) {
    ++summary.shards;
    const ResultStore shard = ResultStore::Open(ShardDir(batch_dir, id), false);
    for (JobRow row : shard.AllJobs()) {
      if (!listed.count(row.key))
        ThrowInvalid("batch merge: shard " + std::to_string(id) + " holds job '" + row.id + "', which batch '" +
                     batch_dir + "' does not list");
      if (const auto other = shard_of.find(row.key); other != shard_of.end())
        ThrowInvalid("batch merge: job '" + row.id + "' is in shards " + std::to_string(other->second) + " and " +
                     std::to_string(id));
      shard_of[row.key] = id;
      const std::string prefix = "shards/" + std::to_string(id) + "/";
      row.out_dir = prefix + row.out_dir;
      if (!row.thumbnail.empty()) row.thumbnail = prefix + row.thumbnail;
      if (main.InsertIfNew(row)) ++summary.added;
      else ++summary.already;
    }
  }
  return summary;
}

}  // namespace restock
