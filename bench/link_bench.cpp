#include "bench/link_bench.h"

#include <omp.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/result_json.h"
#include "bench/common/bench_output.h"
#include "bench/common/json_lines.h"
#include "bench/common/markdown_table.h"
#include "core/backend/link_proxy.h"
#include "core/common/number_text.h"
#include "sim/cell/robot_server.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/task_records.h"
#include "sim/task/task_run.h"
#include "sim/task/scene_draw.h"

namespace restock {
namespace {

// One latency's counts over every seed.
struct LatencyRow {
  int targets = 0, successes = 0, same_outcome = 0, executed_both = 0, skipped_ticks = 0, refused = 0;
  int compared = 0;  // targets tried in either run: one tried in only one of them differs
  long late_cycles = 0;
  double place_diff_mm_sum = 0;
};

// Both ends' logs of one run over the link, for finding what a link did to a target.
void WriteLinkLog(const std::string& dir, uint64_t seed, double latency_ms, const TaskRunResult& run, const ServedCell& cell) {
  std::ostringstream name;
  name << dir << "/link_seed" << seed << "_" << latency_ms << "ms.log";
  std::ofstream f(name.str());
  f << "# the client's link events (wall seconds since connecting)\n";
  for (const std::string& e : run.link_events) f << e << "\n";
  f << "# the served cell's log (sim seconds)\n" << cell.log();
}

std::string LinkCommand(const LinkBenchOptions& opt) {
  std::ostringstream command;
  command << "restock bench link --scenario " << opt.scenario << " --targets " << opt.targets << " --seed " << opt.seed
          << " --seeds " << opt.seeds << " --latency-ms " << CommaList(opt.latencies_ms) << " --jitter-ms "
          << opt.jitter_ms << " --loss " << opt.loss << PlanningBudgetArguments(opt.planning_budget);
  return command.str();
}

// The task over a served cell of the seed's scene, through a proxy adding the latency (none at 0
// without loss); the cell's counters go to `row`.
TaskRunResult RunOverLink(const TaskRunOptions& o, double latency_ms, const LinkBenchOptions& opt, GlContext& gl,
                          LatencyRow& row) {
  ServedCell cell(LoadReachableScenario(opt.scenario, o.seed.value(), DefaultWorldPaths()), /*with_gl=*/true);
  if (cell.port() < 0) ThrowInvalid("bench link: the served cell did not start: " + cell.error());
  std::unique_ptr<LinkProxy> proxy;
  if (latency_ms > 0 || opt.loss > 0) {
    LinkFaults f;
    f.latency_s = latency_ms / 1000;
    f.jitter_s = latency_ms > 0 ? opt.jitter_ms / 1000 : 0;
    f.loss = opt.loss;
    f.seed = o.seed.value();
    auto p = LinkProxy::Start("127.0.0.1", cell.port(), f);
    if (!p.ok()) throw RestockError(p.error());
    proxy = std::move(p).value();
  }
  TaskRunOptions r = o;
  r.backend = "remote://127.0.0.1:" + std::to_string(proxy ? proxy->port() : cell.port());
  TaskRunResult remote = RunShelfRefill(r, gl);
  cell.Stop();
  if (!opt.out.empty()) WriteLinkLog(opt.out, o.seed.value(), latency_ms, remote, cell);
  row.skipped_ticks += remote.skipped_ticks;
  row.late_cycles += cell.stats().overruns;
  row.refused += static_cast<int>(cell.stats().points_refused);
  return remote;
}

// Compares the run over the link with the in-process one, target by target, and logs each record.
void CompareWithInProcess(const TaskRunResult& remote, const TaskRunResult& local, double latency_ms,
                          const LinkBenchOptions& opt, LatencyRow& row, JsonLines& log) {
  auto executed = [](const TargetRecord& t) { return !t.execution.log.empty() && t.execution.stop == ExecutionStop::kCompleted; };
  row.compared += static_cast<int>(std::max(local.targets.size(), remote.targets.size()));
  for (size_t i = 0; i < remote.targets.size(); ++i) {
    const TargetRecord& x = remote.targets[i];
    ++row.targets;
    row.successes += x.success();
    if (i < local.targets.size()) {
      const TargetRecord& y = local.targets[i];
      row.same_outcome += x.cause == y.cause;
      if (executed(x) && executed(y)) {
        ++row.executed_both;
        row.place_diff_mm_sum += 1000 * std::fabs(x.verdict.position_error_m - y.verdict.position_error_m);
      }
    }
    nlohmann::json j = TargetRecordJson(x);
    j["scene_seed"] = remote.seed;
    j["latency_ms"] = latency_ms;
    j["jitter_ms"] = latency_ms > 0 ? opt.jitter_ms : 0;
    j["in_process_cause"] = i < local.targets.size() ? ToString(local.targets[i].cause) : "not_tried";
    log.Append(j);
  }
}


// One latency's row of the table, its JSON entry appended to `out`.
std::vector<std::string> LatencyTableRow(double latency, const LatencyRow& row, const LinkBenchOptions& opt,
                                         nlohmann::json& out) {
  auto pct = [](int a, int b) { return b ? double(a) / b : 0.0; };
  const double diff = row.executed_both ? row.place_diff_mm_sum / row.executed_both : 0;
  const double jitter = latency > 0 ? opt.jitter_ms : 0;
  out["latencies"].push_back({{"latency_ms", latency}, {"jitter_ms", jitter}, {"targets", row.targets},
                              {"successes", row.successes}, {"same_outcome", row.same_outcome}, {"compared", row.compared},
                              {"mean_place_error_difference_mm", diff}, {"late_client_ticks", row.skipped_ticks},
                              {"late_cell_cycles", row.late_cycles}, {"refused_points", row.refused}});
  return {Fixed(latency, 0) + " ms" + (latency == 0 && opt.loss == 0 ? " (direct)" : ""), Fixed(jitter, 0) + " ms",
          std::to_string(row.targets), Percent(pct(row.successes, row.targets)) + " (" + std::to_string(row.successes) + ")",
          Percent(pct(row.same_outcome, row.compared)) + " (" + std::to_string(row.same_outcome) + "/" +
              std::to_string(row.compared) + ")",
          Fixed(diff, 1) + " mm (" + std::to_string(row.executed_both) + ")", std::to_string(row.skipped_ticks),
          std::to_string(row.late_cycles), std::to_string(row.refused)};
}

}  // namespace

void RunLinkBench(LinkBenchOptions opt) {
  if (opt.seeds < 1) ThrowInvalid("--seeds must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/default.yaml";
  if (opt.latencies_ms.empty()) ThrowInvalid("--latency-ms names no latency");
  const std::vector<std::string> targets = SplitCommaList(opt.targets);
  const std::string command = LinkCommand(opt);
  PrintBenchHeader(std::cout, command, "client, served cell and proxy share it, perception on " +
                                           std::to_string(omp_get_max_threads()) + " threads");
  JsonLines log = opt.out.empty() ? JsonLines() : JsonLines(opt.out, "runs.jsonl");
  GlContext gl;
  std::map<double, LatencyRow> rows;
  LatencyRow in_process;
  for (int k = 0; k < opt.seeds; ++k) {
    TaskRunOptions o;
    o.scenario = opt.scenario;
    o.seed = opt.seed + k;
    o.targets = targets;
    o.planning_budget = opt.planning_budget;
    const TaskRunResult local = RunShelfRefill(o, gl);
    for (const TargetRecord& r : local.targets) in_process.successes += r.success(), ++in_process.targets;
    std::cerr << "seed " << *o.seed << " in-process:" << OutcomeLine(local) << "\n";
    for (double latency_ms : opt.latencies_ms) {
      const TaskRunResult remote = RunOverLink(o, latency_ms, opt, gl, rows[latency_ms]);
      CompareWithInProcess(remote, local, latency_ms, opt, rows[latency_ms], log);
      std::cerr << "seed " << *o.seed << " over " << latency_ms << " ms:" << OutcomeLine(remote) << "\n";
    }
  }
  const double in_process_rate = in_process.targets ? double(in_process.successes) / in_process.targets : 0.0;
  std::cout << "\n" << opt.seeds << " seeds, " << opt.seed << ".." << opt.seed + opt.seeds - 1 << ", targets " << opt.targets
            << "; in-process success " << Percent(in_process_rate) << " (" << in_process.successes << "/"
            << in_process.targets << ")\n\n";
  nlohmann::json out = BenchSummary(command);
  out["threads"] = omp_get_max_threads();
  out["seeds"] = {opt.seed, opt.seed + opt.seeds - 1};
  out["in_process"] = {{"targets", in_process.targets}, {"successes", in_process.successes}};
  MarkdownTable table{{"added latency", "jitter", "targets", "success",
                       "same outcome as in-process (of targets tried in either run)",
                       "mean place-error difference (both executed)", "late client ticks", "late cell cycles",
                       "refused points"},
                      {}};
  for (const auto& [latency, row] : rows) table.rows.push_back(LatencyTableRow(latency, row, opt, out));
  PrintTable(std::cout, table);
  if (!opt.out.empty()) WriteResultJson(opt.out + "/link.json", out);
}

}  // namespace restock
