#include "bench/common/bench_store.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "batch/build_info.h"
#include "core/common/expected.h"

namespace restock {

BenchStore::BenchStore(const std::string& dir, const std::string& verb, const std::string& command) : verb_(verb) {
  if (dir.empty()) return;
  if (std::filesystem::exists(StorePath(dir)))
    ThrowInvalid("'" + dir + "' holds a store already (" + StorePath(dir) + "); give the benchmark a new --out");
  store_.emplace(ResultStore::Open(dir, true));
  store_->SetMeta("command", command);
}

void BenchStore::Record(const std::string& scenario, uint64_t seed, const std::map<std::string, std::string>& options,
                        std::vector<TrialRow> trials) {
  if (!store_) return;
  JobRow row;
  row.job = {verb_, scenario, seed, options};
  row.key = JobKey(row.job);
  row.id = JobId(row.job, ordinal_);
  row.ordinal = ordinal_++;
  row.status = JobStatus::kDone;
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  row.started_at = now - row.wall_s;
  row.finished_at = now;
  row.host = HostName();
  row.version = RestockVersion();
  row.trials = std::move(trials);
  store_->Insert(row);
}

std::string MetricsText(const std::map<std::string, double>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : metrics)
    if (std::isfinite(v)) j[k] = v;
  return j.dump();
}

}  // namespace restock
