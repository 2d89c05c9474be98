#include "batch/result_json.h"

#include <fstream>

#include "core/common/expected.h"

namespace restock {
namespace {

using nlohmann::json;

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Takes the wall-time values out of `node`, returning them in the same shape (null: none).
json Extract(json& node) {
  json taken;
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end();) {
      if (IsWallTimeKey(it.key())) {
        taken[it.key()] = std::move(it.value());
        it = node.erase(it);
        continue;
      }
      json sub = Extract(it.value());
      if (!sub.is_null()) taken[it.key()] = std::move(sub);
      ++it;
    }
  } else if (node.is_array()) {
    json subs = json::array();
    bool any = false;
    for (json& element : node) {
      subs.push_back(Extract(element));
      any = any || !subs.back().is_null();
    }
    if (any) taken = std::move(subs);
  }
  return taken;
}

// Puts `taken` back into `node`, the inverse of Extract.
void Restore(json& node, const json& taken) {
  if (taken.is_object()) {
    for (const auto& [key, value] : taken.items()) {
      if (IsWallTimeKey(key) || !node.contains(key))
        node[key] = value;
      else
        Restore(node[key], value);
    }
  } else if (taken.is_array() && node.is_array()) {
    for (size_t i = 0; i < taken.size() && i < node.size(); ++i) Restore(node[i], taken[i]);
  }
}

}  // namespace

bool IsWallTimeKey(const std::string& key) {
  // What ran, where and how fast.
  static const char* const kExecutionKeys[] = {"command", "machine", "host", "threads", "hardware_threads"};
  for (const char* k : kExecutionKeys)
    if (key == k) return true;
  // A statistic of wall times is one too: plan_time_s_median as plan_time_s.
  std::string base = key;
  for (const char* stat : {"_median", "_p95", "_mean", "_min", "_max"})
    if (EndsWith(base, stat)) base.resize(base.size() - std::string(stat).size());
  // Success within wall-time budgets (bench planning's success_at_s, hard_success_at_s).
  if (base == "success_at_s" || EndsWith(base, "_success_at_s")) return true;
  return base == "wall_s" || EndsWith(base, "_wall_s") || base == "time_s" || EndsWith(base, "_time_s");
}

json SeparateWallTime(json doc) {
  if (!doc.is_object()) ThrowInvalid("a result document must be a JSON object");
  if (doc.contains("wall_time")) ThrowInvalid("a result document already has a 'wall_time' section");
  json taken = Extract(doc);
  doc["wall_time"] = taken.is_null() ? json::object() : std::move(taken);
  return doc;
}

json MergeWallTime(json doc) {
  if (!doc.is_object() || !doc.contains("wall_time")) return doc;
  const json taken = std::move(doc["wall_time"]);
  doc.erase("wall_time");
  Restore(doc, taken);
  return doc;
}

void WriteResultJson(const std::filesystem::path& path, const json& doc) {
  const std::string text = SeparateWallTime(doc).dump(2) + "\n";
  std::ofstream f(path, std::ios::binary);
  if (!(f << text)) ThrowInvalid("cannot write the result file '" + path.string() + "'");
}

nlohmann::json BudgetJson(const BudgetSpec& budget) {
  return {{"kind", budget.Kind()}, {"queries", budget.queries}, {"wall_limit_seconds", budget.wall_s}};
}

}  // namespace restock
