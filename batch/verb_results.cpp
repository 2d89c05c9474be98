#include "batch/verb_results.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "batch/result_json.h"
#include "core/common/expected.h"
#include "core/common/number_text.h"

namespace restock {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<json> ReadJson(const fs::path& path) {
  if (!fs::is_regular_file(path)) return std::nullopt;
  std::ifstream in(path);
  try {
    return MergeWallTime(json::parse(in));
  } catch (const json::exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, "'" + path.string() + "' is malformed: " + e.what()));
  }
}

// A number from a JSON path, NaN when absent (metrics keep only what the verb reported).
double Number(const json& j, const json::json_pointer& p) {
  return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : std::nan("");
}

std::string Option(const Job& job, const std::string& key, const std::string& fallback) {
  const auto it = job.options.find(key);
  return it == job.options.end() ? fallback : it->second;
}

// The controller a run's trial is grouped by: its grasp control, marked when the reactive layer is off.
std::string ControllerLabel(const std::string& grasp_control, bool reactive) {
  return grasp_control + (reactive ? "" : "/no-reactive");
}

// Only finite numbers go into a trial's metrics.
void Put(json& metrics, const std::string& name, double v) {
  if (std::isfinite(v)) metrics[name] = v;
}

// The planning budget a result ran with (its `planning_budget`), so the store says which kind:
// budget_queries > 0 counts work; budget_wall_limit_seconds > 0 is wall time (both: either).
void PutBudget(json& metrics, const json& holder) {
  Put(metrics, "budget_queries", Number(holder, "/planning_budget/queries"_json_pointer));
  Put(metrics, "budget_wall_limit_seconds", Number(holder, "/planning_budget/wall_limit_seconds"_json_pointer));
}

}  // namespace

std::vector<TrialRow> RunResultTrials(const json& r) {
  std::vector<TrialRow> trials;
  const json& o = r.at("options");
  for (const json& t : r.at("targets")) {
    TrialRow row;
    row.target = t.at("label").get<std::string>();
    row.planner = o.at("planner").get<std::string>();
    row.controller = ControllerLabel(o.at("grasp_control").get<std::string>(), o.at("reactive").get<bool>());
    row.method = o.at("method").get<std::string>();
    row.success = t.at("outcome").get<std::string>() == "success";
    row.cause = row.success ? "" : t.at("cause").get<std::string>();
    json metrics = json::object();
    for (const auto& [stage, time] : t.at("times").items()) {
      row.wall_s += time.at("wall_s").get<double>();
      Put(metrics, stage + "_wall_s", time.at("wall_s").get<double>());
    }
    Put(metrics, "place_error_mm", Number(t, "/pose_error_at_place/position_mm"_json_pointer));
    Put(metrics, "grasp_error_mm", Number(t, "/pose_error_at_grasp/trans_mm"_json_pointer));
    Put(metrics, "slip_mm", Number(t, "/slip_mm"_json_pointer));
    Put(metrics, "peak_press_n", Number(t, "/peak_press_n"_json_pointer));
    metrics["within_reach"] = t.at("within_reach").get<bool>();
    Put(metrics, "planning_queries", Number(t, "/planning/queries"_json_pointer));
    PutBudget(metrics, o);
    row.metrics = metrics.dump();
    trials.push_back(row);
  }
  return trials;
}

namespace {

std::vector<TrialRow> RecognizeTrials(const json& r) {
  TrialRow row;
  row.target = r.at("target").get<std::string>();
  row.method = r.at("method").get<std::string>();
  row.wall_s = r.at("time_s").at("total").get<double>();
  const bool recognized = r.at("recognized").get<bool>();
  json metrics = {{"fitness", r.at("fitness").get<double>()}};
  if (!r.contains("judged")) {
    // A recorded cloud has no ground truth: the recognizer's own answer is all there is.
    row.success = recognized;
    row.cause = recognized ? "" : "not_recognized";
  } else {
    const json& g = r.at("judged");
    const bool present = g.at("present").get<bool>(), right = g.at("right_cluster").get<bool>();
    row.success = present ? recognized && right : !recognized;
    row.cause = row.success ? "" : !present ? "false_positive" : !recognized ? "not_recognized" : "wrong_cluster";
    metrics["localized"] = g.at("localized").get<bool>();
    Put(metrics, "pose_error_mm", Number(g, "/trans_mm"_json_pointer));
    Put(metrics, "pose_error_deg", Number(g, "/rot_deg"_json_pointer));
  }
  row.metrics = metrics.dump();
  return {row};
}

std::vector<TrialRow> PlanTrials(const json& r) {
  TrialRow row;
  row.target = r.at("target").get<std::string>();
  row.planner = r.at("planner").get<std::string>();
  row.method = r.at("perception").at("method").get<std::string>();
  row.success = r.at("planned").get<bool>();
  row.cause = row.success ? "" : r.at("cause").get<std::string>();
  row.wall_s = r.at("total_time_s").get<double>();
  json metrics = json::object();
  Put(metrics, "plan_time_s", Number(r, "/plan_time_s"_json_pointer));
  Put(metrics, "motion_s", Number(r, "/duration_s"_json_pointer));
  PutBudget(metrics, r);
  row.metrics = metrics.dump();
  return {row};
}

std::vector<TrialRow> ProbeTrials(const json& r) {
  std::vector<TrialRow> trials;
  for (const json& t : r.at("trials")) {
    TrialRow row;
    row.target = t.at("target").get<std::string>();
    row.success = t.at("success").get<bool>();
    row.cause = t.at("cause").get<std::string>();
    row.wall_s = t.at("wall_s").get<double>();
    trials.push_back(row);
  }
  return trials;
}

std::string ResultFile(const Job& job) { return job.verb == "plan" ? "plan.json" : "result.json"; }

}  // namespace

std::optional<std::vector<TrialRow>> ReadVerbTrials(const Job& job, const std::string& out_dir) {
  const fs::path file = fs::path(out_dir) / ResultFile(job);
  const auto r = ReadJson(file);
  if (!r) return std::nullopt;
  try {
    if (job.verb == "run") return RunResultTrials(*r);
    if (job.verb == "recognize") return RecognizeTrials(*r);
    if (job.verb == "plan") return PlanTrials(*r);
    if (job.verb == "probe") return ProbeTrials(*r);
  } catch (const json::exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, "'" + file.string() + "' lacks a field: " + e.what()));
  }
  ThrowInvalid("batch: no result reader for verb '" + job.verb + "'");
}

std::vector<TrialRow> FailedTrials(const Job& job, JobStatus status, double wall_s) {
  std::vector<std::string> targets;
  if (job.options.count("target")) targets.push_back(job.options.at("target"));
  if (job.options.count("targets"))
    for (const std::string& t : SplitCommaList(job.options.at("targets"))) targets.push_back(t);
  if (targets.empty()) targets.push_back("");
  std::vector<TrialRow> trials;
  for (const std::string& t : targets) {
    TrialRow row;
    row.target = t;
    if (job.verb == "run" || job.verb == "plan") row.planner = Option(job, "planner", "STOMP");
    if (job.verb == "run")
      row.controller = ControllerLabel(Option(job, "grasp-control", "slipping"), !job.options.count("no-reactive"));
    if (job.verb != "probe") row.method = Option(job, "method", "fast");  // every verb's default
    row.cause = ToString(status);
    row.wall_s = wall_s;
    trials.push_back(row);
  }
  return trials;
}

std::string JobThumbnail(const Job& job, const std::string& out_dir) {
  const std::vector<std::string> candidates =
      job.verb == "run" ? std::vector<std::string>{"workspace_after.png", "workspace_before.png"}
      : job.verb == "recognize" ? std::vector<std::string>{"alignment_icp.png", "stage4_clusters.png"}
      : job.verb == "plan" ? std::vector<std::string>{"scene_path.png"}
                           : std::vector<std::string>{"probe.png"};
  for (const std::string& c : candidates)
    if (fs::is_regular_file(fs::path(out_dir) / c)) return c;
  return "";
}

}  // namespace restock
