#include "batch/job.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/common/expected.h"
#include "core/common/yaml_fields.h"

namespace restock {
namespace {

// Verbs that take one --target, so a batch runs one job per target.
bool TakesOneTarget(const std::string& verb) { return verb == "recognize" || verb == "plan"; }

// Filesystem-safe: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string Safe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  return out;
}

uint64_t ParseSeed(const std::string& text, const std::string& whole) {
  size_t used = 0;
  unsigned long long v = 0;
  try {
    if (text.empty() || text[0] == '-') throw std::invalid_argument("sign");
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) ThrowInvalid("seed range '" + whole + "': '" + text + "' is not a seed");
  return v;
}

// The jobs of one entry of a jobs file or of the CLI's form.
void AppendJobs(const std::string& verb, const std::string& scenario, uint64_t first, uint64_t last,
                const std::vector<std::string>& targets, const std::map<std::string, std::string>& options,
                std::vector<Job>& jobs) {
  // Checked before a job is made: the seed count first, so that the product cannot overflow.
  const uint64_t per_seed = TakesOneTarget(verb) ? std::max<size_t>(targets.size(), 1) : 1;
  if (last - first >= kMaxBatchJobs || (last - first + 1) * per_seed + jobs.size() > kMaxBatchJobs)
    ThrowInvalid("seed range " + std::to_string(first) + ":" + std::to_string(last) + " makes the batch more than " +
                 std::to_string(kMaxBatchJobs) + " jobs");
  for (uint64_t seed = first;; ++seed) {
    Job base{verb, scenario, seed, options};
    if (TakesOneTarget(verb)) {
      if (targets.empty()) ThrowInvalid("batch: verb '" + verb + "' needs --targets (it takes one target per job)");
      for (const std::string& t : targets) {
        Job j = base;
        j.options["target"] = t;
        jobs.push_back(j);
      }
    } else {
      if (!targets.empty()) {
        std::string list;
        for (const auto& t : targets) list += (list.empty() ? "" : ",") + t;
        base.options["targets"] = list;
      }
      jobs.push_back(base);
    }
    if (seed == last) break;
  }
}

// Two equal jobs would be one job run twice: refused, naming it.
void RejectDuplicates(const std::vector<Job>& jobs, const std::string& where) {
  std::set<std::string> keys;
  for (const Job& j : jobs)
    if (!keys.insert(JobKey(j)).second) ThrowInvalid(where + ": the job '" + JobKey(j) + "' is listed twice");
}

}  // namespace

const std::map<std::string, std::vector<std::string>>& BatchVerbOptions() {
  static const std::map<std::string, std::vector<std::string>> options = {
      {"run", {"targets", "planner", "grasp-control", "no-reactive", "method", "board", "video-fps", "threads",
               "retries", "carry-tilt-deg", "planning-queries", "planning-time-s"}},
      {"recognize", {"target", "method", "config"}},
      {"plan", {"target", "planner", "method", "board", "place-y", "planning-queries", "planning-time-s"}},
      {"probe", {"behaviour", "sleep-s", "success-rate", "target", "memory-mb"}},
  };
  return options;
}

std::string JobKey(const Job& job) {
  std::ostringstream key;
  key << job.verb << " " << job.scenario << " " << job.seed;
  for (const auto& [k, v] : job.options) key << " " << k << "=" << v;  // std::map: sorted
  return key.str();
}

std::string JobId(const Job& job, size_t ordinal) {
  char number[32];
  std::snprintf(number, sizeof number, "%05zu", ordinal);
  std::string id = std::string(number) + "-" + job.verb;
  if (!job.scenario.empty()) id += "-" + std::filesystem::path(job.scenario).stem().string();
  id += "-s" + std::to_string(job.seed);
  if (auto t = job.options.find("target"); t != job.options.end()) id += "-" + t->second;
  return Safe(id);
}

std::vector<std::string> JobArguments(const Job& job, const std::string& out_dir) {
  std::vector<std::string> args = {job.verb};
  if (!job.scenario.empty()) args.insert(args.end(), {"--scenario", job.scenario});
  args.insert(args.end(), {"--seed", std::to_string(job.seed)});
  for (const auto& [k, v] : job.options) {
    args.push_back("--" + k);
    if (v != "true") args.push_back(v);  // a flag
  }
  args.insert(args.end(), {"--out", out_dir});
  return args;
}

void ValidateJob(const Job& job) {
  const auto& verbs = BatchVerbOptions();
  const auto verb = verbs.find(job.verb);
  if (verb == verbs.end()) ThrowInvalid("batch: unknown verb '" + job.verb + "' (run, recognize, plan or probe)");
  for (const auto& [k, v] : job.options) {
    bool known = false;
    for (const auto& o : verb->second) known = known || o == k;
    if (!known) {
      std::string list;
      for (const auto& o : verb->second) list += (list.empty() ? "" : ", ") + o;
      ThrowInvalid("batch: verb '" + job.verb + "' has no option '" + k + "' (its options: " + list + ")");
    }
    if (v.empty()) ThrowInvalid("batch: option '" + k + "' of verb '" + job.verb + "' has no value");
  }
  if (job.verb != "probe") {
    if (job.scenario.empty()) ThrowInvalid("batch: verb '" + job.verb + "' needs a scenario");
    if (!std::filesystem::is_regular_file(job.scenario))
      ThrowInvalid("batch: scenario '" + job.scenario + "' does not exist");
  }
  if (TakesOneTarget(job.verb) && !job.options.count("target"))
    ThrowInvalid("batch: verb '" + job.verb + "' needs a target");
}

std::pair<uint64_t, uint64_t> ParseSeedRange(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) {
    const uint64_t s = ParseSeed(text, text);
    return {s, s};
  }
  const uint64_t a = ParseSeed(text.substr(0, colon), text), b = ParseSeed(text.substr(colon + 1), text);
  if (b < a) ThrowInvalid("seed range '" + text + "' ends before it begins");
  return {a, b};
}

std::vector<Job> ExpandBatch(const BatchSpec& spec) {
  std::vector<Job> jobs;
  const std::vector<std::string> scenarios = spec.verb == "probe" && spec.scenarios.empty()
                                                 ? std::vector<std::string>{""} : spec.scenarios;
  if (scenarios.empty()) ThrowInvalid("batch: --scenario names no file");
  for (const std::string& s : scenarios) {
    const std::string path = s.empty() ? s : std::filesystem::absolute(s).lexically_normal().string();
    AppendJobs(spec.verb, path, spec.first_seed, spec.last_seed, spec.targets, spec.options, jobs);
  }
  for (const Job& j : jobs) ValidateJob(j);
  RejectDuplicates(jobs, "batch");
  return jobs;
}

std::vector<Job> LoadJobsFile(const std::string& path) {
  const Field root = Field::Load(path);
  root.RequireKeysIn({"jobs"});
  const Field list = root["jobs"];
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  std::vector<Job> jobs;
  for (size_t i = 0; i < list.SizeAtMost(kMaxBatchJobs); ++i) {
    const Field e = list.At(i);
    e.RequireKeysIn({"verb", "scenario", "seed", "seeds", "targets", "options"});
    const std::string verb = e["verb"].AsString();
    std::string scenario;
    if (e.Has("scenario")) scenario = (dir / e["scenario"].AsString()).lexically_normal().string();
    if (e.Has("seed") == e.Has("seeds")) e.Fail("give either 'seed' or 'seeds' (\"A:B\")");
    std::pair<uint64_t, uint64_t> seeds;
    try {
      seeds = ParseSeedRange(e.Has("seed") ? e["seed"].AsString() : e["seeds"].AsString());
    } catch (const RestockError& err) {
      e[e.Has("seed") ? "seed" : "seeds"].Fail(err.what());
    }
    std::vector<std::string> targets;
    if (e.Has("targets"))
      for (size_t t = 0; t < e["targets"].SizeAtMost(kMaxListedTargets); ++t) targets.push_back(e["targets"].At(t).AsString());
    std::map<std::string, std::string> options;
    if (e.Has("options"))
      for (const std::string& k : e["options"].Keys()) options[k] = e["options"][k].AsString();
    const size_t before = jobs.size();
    try {
      AppendJobs(verb, scenario, seeds.first, seeds.second, targets, options, jobs);
      for (size_t j = before; j < jobs.size(); ++j) ValidateJob(jobs[j]);
    } catch (const RestockError& err) {
      e.Fail(err.what());
    }
  }
  if (jobs.empty()) root["jobs"].Fail("lists no job");
  RejectDuplicates(jobs, path);
  return jobs;
}

std::string JobsToJson(const std::vector<Job>& jobs) {
  nlohmann::json a = nlohmann::json::array();
  for (const Job& j : jobs)
    a.push_back({{"verb", j.verb}, {"scenario", j.scenario}, {"seed", j.seed}, {"options", j.options}});
  return a.dump();
}

std::vector<Job> JobsFromJson(const std::string& text, const std::string& where) {
  std::vector<Job> jobs;
  try {
    for (const auto& e : nlohmann::json::parse(text))
      jobs.push_back({e.at("verb").get<std::string>(), e.at("scenario").get<std::string>(),
                      e.at("seed").get<uint64_t>(), e.at("options").get<std::map<std::string, std::string>>()});
  } catch (const nlohmann::json::exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, where + ": the batch's job list is malformed: " + e.what()));
  }
  return jobs;
}

}  // namespace restock
