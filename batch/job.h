// A batch job: one verb on one scenario with one seed and its options, and how batches are
// written down (the CLI's --verb/--scenario/--seeds form, or a jobs file).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace restock {

/// The verbs a batch can run, and the options each accepts (as `--NAME VALUE` on its command line;
/// a value "true" for a flag such as run's no-reactive). `probe` is a trivial job that tests and
/// sizes the batch layer itself.
const std::map<std::string, std::vector<std::string>>& BatchVerbOptions();

/// The most jobs one batch holds (ours: 100,000 task runs of a minute each are more than a day on
/// a 64-core cluster; the limit keeps a typo in a seed range from filling memory).
constexpr size_t kMaxBatchJobs = 100'000;
/// The most targets one jobs-file entry lists.
constexpr size_t kMaxListedTargets = 64;

/// One job. Plain data; its key is its identity in a store, so two jobs with the same key are one.
struct Job {
  std::string verb;
  std::string scenario;  // absolute path ("" for probe)
  uint64_t seed = 0;
  std::map<std::string, std::string> options;
};

/// "verb scenario seed k=v ..." (options sorted): unique per job, the store's primary key.
std::string JobKey(const Job& job);

/// "00012-run-default-s7[-E]": the job's folder name, readable and unique within its batch
/// (`ordinal` is the job's place in the batch).
std::string JobId(const Job& job, size_t ordinal);

/// The job's command line after the binary: "VERB --scenario S --seed N --OPTION V ... --out DIR".
std::vector<std::string> JobArguments(const Job& job, const std::string& out_dir);

/// Throws RestockError naming the verb or option unless the job is one a batch can run.
void ValidateJob(const Job& job);

/// A batch from the CLI's form: every scenario x every seed in [first, last]; for recognize and
/// plan one job per target (they take one), for run one job with the target list.
struct BatchSpec {
  std::string verb;
  std::vector<std::string> scenarios;
  uint64_t first_seed = 0, last_seed = 0;
  std::vector<std::string> targets;
  std::map<std::string, std::string> options;
};
std::vector<Job> ExpandBatch(const BatchSpec& spec);

/// "A:B" (inclusive) or "A" as a seed range; throws naming the text when it is not one.
std::pair<uint64_t, uint64_t> ParseSeedRange(const std::string& text);

/// A jobs file (YAML; JSON is YAML too): `jobs:` a list of entries with verb, scenario (relative
/// to the file), seed or seeds ("A:B"), targets, options. Errors name the file and the field.
std::vector<Job> LoadJobsFile(const std::string& path);

/// The jobs as JSON and back: what a store keeps so a resumed batch or a Slurm shard runs exactly
/// the jobs the batch was started with.
std::string JobsToJson(const std::vector<Job>& jobs);
std::vector<Job> JobsFromJson(const std::string& text, const std::string& where);

}  // namespace restock
