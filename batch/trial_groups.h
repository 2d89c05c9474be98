// Trials grouped the way results are compared: by verb, scenario, target, planner, controller
// and perception method. `status`, `regress` and `report` all count through this one function.
#pragma once

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "batch/result_store.h"

namespace restock {

/// What a success rate is reported for. The scenario is its file's stem, so a baseline made on
/// one machine compares with a batch on another.
struct GroupKey {
  std::string verb, scenario, target, planner, controller, method;
  bool operator<(const GroupKey& o) const {
    return std::tie(verb, scenario, target, planner, controller, method) <
           std::tie(o.verb, o.scenario, o.target, o.planner, o.controller, o.method);
  }
  bool operator==(const GroupKey& o) const { return !(*this < o) && !(o < *this); }
};

/// "run default E STOMP slipping fast": the non-empty fields in order.
std::string GroupLabel(const GroupKey& key);

/// A group's counts and times.
struct GroupCounts {
  GroupKey key;
  int successes = 0, trials = 0;
  std::map<std::string, int> causes;  // failure cause -> count
  std::vector<double> wall_s;         // each trial's wall time
};

/// Every trial of `jobs` in its group, groups in key order.
std::vector<GroupCounts> GroupTrials(const std::vector<JobRow>& jobs);

/// The scenario's name as groups use it: its file's stem ("" for none).
std::string ScenarioName(const std::string& scenario_path);

}  // namespace restock
