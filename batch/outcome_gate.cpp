#include "batch/outcome_gate.h"

#include <fstream>

#include "batch/trial_groups.h"
#include "core/common/expected.h"

namespace restock {
namespace {

constexpr const char* kOutcomesFormat = "restock-outcomes-1";

std::string TrialName(const Job& job, const std::string& target) {
  std::string name = job.verb + " " + ScenarioName(job.scenario) + " s" + std::to_string(job.seed);
  for (const auto& [k, v] : job.options)  // std::map: sorted; the targets are the trials' own
    if (k != "target" && k != "targets") name += " " + k + "=" + v;
  return target.empty() ? name : name + " " + target;
}

}  // namespace

TrialOutcomes OutcomesOf(const std::vector<JobRow>& jobs) {
  TrialOutcomes out;
  for (const JobRow& j : jobs)
    for (const TrialRow& t : j.trials) out[TrialName(j.job, t.target)] = t.success ? "success" : t.cause;
  return out;
}

nlohmann::json OutcomesJson(const TrialOutcomes& outcomes, const std::string& command, const std::string& version) {
  return {{"format", kOutcomesFormat}, {"command", command}, {"version", version}, {"outcomes", outcomes}};
}

TrialOutcomes LoadOutcomes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RestockError(MakeError(ErrorCode::kNotFound, "outcomes file '" + path + "' cannot be read"));
  std::string field = "(the file)";
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    field = "format";
    if (j.at("format") != kOutcomesFormat) ThrowInvalid("outcomes file '" + path + "': format is not " + std::string(kOutcomesFormat));
    field = "outcomes";
    TrialOutcomes out;
    for (const auto& [trial, outcome] : j.at("outcomes").items()) {
      field = "outcomes[\"" + trial + "\"]";
      out[trial] = outcome.get<std::string>();
      if (out[trial].empty()) ThrowInvalid("outcomes file '" + path + "': " + field + " is empty");
    }
    if (out.empty()) ThrowInvalid("outcomes file '" + path + "': no outcome is committed");
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, "outcomes file '" + path + "': field " + field + ": " + e.what()));
  }
}

std::vector<OutcomeChange> CompareOutcomes(const TrialOutcomes& expected, const TrialOutcomes& got) {
  std::vector<OutcomeChange> changes;
  auto e = expected.begin();
  auto g = got.begin();
  // Both maps are sorted by trial: one merge pass finds every change.
  while (e != expected.end() || g != got.end()) {
    if (g == got.end() || (e != expected.end() && e->first < g->first)) {
      changes.push_back({e->first, e->second, ""});
      ++e;
    } else if (e == expected.end() || g->first < e->first) {
      changes.push_back({g->first, "", g->second});
      ++g;
    } else {
      if (e->second != g->second) changes.push_back({e->first, e->second, g->second});
      ++e, ++g;
    }
  }
  return changes;
}

}  // namespace restock
