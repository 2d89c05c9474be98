#include "batch/store_export.h"

#include <nlohmann/json.hpp>
#include <set>

#include "batch/trial_groups.h"

namespace restock {
namespace {

using nlohmann::json;

// The columns both formats share, for one trial of one job.
json TrialRecord(const JobRow& j, const TrialRow& t) {
  return {{"job_id", j.id}, {"verb", j.job.verb}, {"scenario", ScenarioName(j.job.scenario)},
          {"scenario_file", j.job.scenario}, {"seed", j.job.seed}, {"options", json(j.job.options).dump()},
          {"status", ToString(j.status)}, {"exit_code", j.exit_code}, {"signal", j.signal},
          {"target", t.target}, {"planner", t.planner}, {"controller", t.controller}, {"method", t.method},
          {"success", t.success}, {"cause", t.cause}, {"trial_wall_s", t.wall_s}, {"job_wall_s", j.wall_s},
          {"started_at", j.started_at}, {"finished_at", j.finished_at}, {"host", j.host}, {"version", j.version},
          {"shard", j.shard}, {"out_dir", j.out_dir}};
}

std::string CsvField(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

void ExportCsv(const std::vector<JobRow>& jobs, std::ostream& out) {
  std::set<std::string> metric_names;
  for (const JobRow& j : jobs)
    for (const TrialRow& t : j.trials)
      for (const auto& [k, v] : json::parse(t.metrics).items()) metric_names.insert(k);
  const json header_row = TrialRecord(JobRow{}, TrialRow{});
  std::vector<std::string> columns;
  for (const auto& [k, v] : header_row.items()) columns.push_back(k);  // nlohmann orders keys
  bool first = true;
  for (const std::string& c : columns) out << (first ? "" : ",") << c, first = false;
  for (const std::string& m : metric_names) out << ",metric_" << m;
  out << "\n";
  for (const JobRow& j : jobs)
    for (const TrialRow& t : j.trials) {
      const json r = TrialRecord(j, t), metrics = json::parse(t.metrics);
      first = true;
      for (const std::string& c : columns) out << (first ? "" : ",") << CsvField(r.at(c)), first = false;
      for (const std::string& m : metric_names) out << "," << (metrics.contains(m) ? CsvField(metrics.at(m)) : "");
      out << "\n";
    }
}

void ExportJsonl(const std::vector<JobRow>& jobs, std::ostream& out) {
  for (const JobRow& j : jobs)
    for (const TrialRow& t : j.trials) {
      json r = TrialRecord(j, t);
      r["metrics"] = json::parse(t.metrics);
      r["stderr_tail"] = j.stderr_tail;
      out << r.dump() << "\n";
    }
}

}  // namespace restock
