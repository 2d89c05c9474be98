#include "batch/trial_groups.h"

#include <filesystem>

namespace restock {

std::string ScenarioName(const std::string& path) {
  return path.empty() ? "" : std::filesystem::path(path).stem().string();
}

std::string GroupLabel(const GroupKey& k) {
  std::string label;
  for (const std::string* f : {&k.verb, &k.scenario, &k.target, &k.planner, &k.controller, &k.method})
    if (!f->empty()) label += (label.empty() ? "" : " ") + *f;
  return label;
}

std::vector<GroupCounts> GroupTrials(const std::vector<JobRow>& jobs) {
  std::map<GroupKey, GroupCounts> groups;
  for (const JobRow& j : jobs)
    for (const TrialRow& t : j.trials) {
      const GroupKey key{j.job.verb, ScenarioName(j.job.scenario), t.target, t.planner, t.controller, t.method};
      GroupCounts& g = groups[key];
      g.key = key;
      ++g.trials;
      g.successes += t.success;
      if (!t.success) ++g.causes[t.cause];
      g.wall_s.push_back(t.wall_s);
    }
  std::vector<GroupCounts> out;
  for (auto& [key, g] : groups) out.push_back(std::move(g));
  return out;
}

}  // namespace restock
