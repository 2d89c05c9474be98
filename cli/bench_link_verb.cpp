// `restock bench link`: the whole task over the remote link against added latency (docs/backend.md).
// Each seed runs in-process once, then over the links of a served cell (sim/cell/robot_server.h) on
// loopback, directly and through LinkProxy with each added latency and its jitter. The table gives
// task success per latency and how many targets ended as they did in-process.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "batch/result_json.h"
#include "cli/bench_context.h"
#include "sim/task/task_records.h"
#include "cli/verbs.h"
#include "core/backend/link_proxy.h"
#include "sim/scenario/repository_root.h"
#include "sim/cell/robot_server.h"
#include "sim/task/task_run.h"

namespace restock {
namespace {

struct LinkBenchOptions {
  std::string scenario;
  std::string targets = "F";
  uint64_t seed = 1;
  int seeds = 20;
  std::vector<double> latencies_ms = {0, 10, 20, 50};
  double jitter_ms = 5;
  double loss = 0;
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;
  std::string out;
};

struct Row {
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

void RunLinkBench(LinkBenchOptions opt) {
  if (opt.seeds < 1) ThrowInvalid("--seeds must be at least 1");
  if (opt.scenario.empty()) opt.scenario = RepositoryRoot() + "/scenes/default.yaml";
  const std::vector<double>& latencies = opt.latencies_ms;
  if (latencies.empty()) ThrowInvalid("--latency-ms names no latency");
  std::ostringstream latency_list;
  for (size_t i = 0; i < latencies.size(); ++i) latency_list << (i ? "," : "") << latencies[i];
  const std::vector<std::string> targets = TargetList(opt.targets);
  std::ofstream log;
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    log.open(opt.out + "/runs.jsonl");  // each run as it finishes: a kill loses nothing done
  }
  std::ostringstream command;
  command << "restock bench link --scenario " << opt.scenario << " --targets " << opt.targets << " --seed " << opt.seed
          << " --seeds " << opt.seeds << " --latency-ms " << latency_list.str() << " --jitter-ms " << opt.jitter_ms
          << " --loss " << opt.loss << PlanningBudgetArguments(opt.planning_budget);
  std::cout << "# " << command.str() << "\n# " << MachineLine() << "; client, served cell and proxy share it, perception on "
            << omp_get_max_threads() << " threads\n";
  GlContext gl;
  std::map<double, Row> rows;
  Row inproc_row;
  for (int k = 0; k < opt.seeds; ++k) {
    const uint64_t seed = opt.seed + k;
    TaskRunOptions o;
    o.scenario = opt.scenario;
    o.seed = seed;
    o.targets = targets;
    o.planning_budget = opt.planning_budget;
    const TaskRunResult local = RunShelfRefill(o, gl);
    for (const TargetRecord& r : local.targets) inproc_row.successes += r.success(), ++inproc_row.targets;
    std::cerr << "seed " << seed << " in-process:";
    for (const TargetRecord& r : local.targets) std::cerr << " " << r.label << " " << ToString(r.cause);
    std::cerr << "\n";
    for (double latency_ms : latencies) {
      ServedCell cell(opt.scenario, seed, /*with_gl=*/true);
      if (cell.port() < 0) ThrowInvalid("bench link: the served cell did not start: " + cell.error());
      std::unique_ptr<LinkProxy> proxy;
      if (latency_ms > 0 || opt.loss > 0) {
        LinkFaults f;
        f.latency_s = latency_ms / 1000;
        f.jitter_s = latency_ms > 0 ? opt.jitter_ms / 1000 : 0;
        f.loss = opt.loss;
        f.seed = seed;
        auto p = LinkProxy::Start("127.0.0.1", cell.port(), f);
        if (!p.ok()) throw RestockError(p.error());
        proxy = std::move(p).value();
      }
      TaskRunOptions r = o;
      r.backend = "remote://127.0.0.1:" + std::to_string(proxy ? proxy->port() : cell.port());
      const TaskRunResult remote = RunShelfRefill(r, gl);
      cell.Stop();
      if (!opt.out.empty()) WriteLinkLog(opt.out, seed, latency_ms, remote, cell);
      Row& row = rows[latency_ms];
      row.skipped_ticks += remote.skipped_ticks;
      row.late_cycles += cell.stats().overruns;
      row.refused += static_cast<int>(cell.stats().points_refused);
      row.compared += static_cast<int>(std::max(local.targets.size(), remote.targets.size()));
      std::cerr << "seed " << seed << " over " << latency_ms << " ms:";
      for (size_t i = 0; i < remote.targets.size(); ++i) {
        const TargetRecord& x = remote.targets[i];
        ++row.targets;
        row.successes += x.success();
        std::cerr << " " << x.label << " " << ToString(x.cause);
        if (i < local.targets.size()) {
          const TargetRecord& y = local.targets[i];
          row.same_outcome += x.cause == y.cause;
          auto executed = [](const TargetRecord& t) { return !t.execution.log.empty() && t.execution.stop == ExecutionStop::kCompleted; };
          if (executed(x) && executed(y)) {
            ++row.executed_both;
            row.place_diff_mm_sum += 1000 * std::fabs(x.verdict.position_error_m - y.verdict.position_error_m);
          }
        }
        if (log.is_open()) {
          nlohmann::json j = TargetRecordJson(x);
          j["scene_seed"] = seed;
          j["latency_ms"] = latency_ms;
          j["jitter_ms"] = latency_ms > 0 ? opt.jitter_ms : 0;
          j["in_process_cause"] = i < local.targets.size() ? ToString(local.targets[i].cause) : "not tried";
          log << j.dump() << std::endl;
        }
      }
      std::cerr << "\n";
    }
  }
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : 0.0; };
  std::cout << "\n" << opt.seeds << " seeds, " << opt.seed << ".." << opt.seed + opt.seeds - 1 << ", targets " << opt.targets
            << "; in-process success " << std::fixed << std::setprecision(1) << pct(inproc_row.successes, inproc_row.targets)
            << "% (" << inproc_row.successes << "/" << inproc_row.targets << ")\n\n"
            << "| added latency | jitter | targets | success | same outcome as in-process (of targets tried in either run) | mean place-error difference (both executed) | late client ticks | late cell cycles | refused points |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json out;
  out["command"] = command.str();
  out["machine"] = MachineLine();
  out["threads"] = omp_get_max_threads();
  out["seeds"] = {opt.seed, opt.seed + opt.seeds - 1};
  out["in_process"] = {{"targets", inproc_row.targets}, {"successes", inproc_row.successes}};
  for (const auto& [latency, row] : rows) {
    const double diff = row.executed_both ? row.place_diff_mm_sum / row.executed_both : 0;
    std::cout << "| " << std::setprecision(0) << latency << " ms" << (latency == 0 && opt.loss == 0 ? " (direct)" : "") << " | "
              << (latency > 0 ? opt.jitter_ms : 0) << " ms | " << row.targets << " | " << std::setprecision(1)
              << pct(row.successes, row.targets) << "% (" << row.successes << ") | " << pct(row.same_outcome, row.compared) << "% ("
              << row.same_outcome << "/" << row.compared << ") | " << diff << " mm (" << row.executed_both << ") | " << row.skipped_ticks << " | "
              << row.late_cycles << " | " << row.refused << " |\n";
    out["latencies"].push_back({{"latency_ms", latency}, {"jitter_ms", latency > 0 ? opt.jitter_ms : 0}, {"targets", row.targets},
                                {"successes", row.successes}, {"same_outcome", row.same_outcome}, {"compared", row.compared},
                                {"mean_place_error_difference_mm", diff}, {"late_client_ticks", row.skipped_ticks},
                                {"late_cell_cycles", row.late_cycles}, {"refused_points", row.refused}});
  }
  if (!opt.out.empty()) WriteResultJson(opt.out + "/link.json", out);
}

}  // namespace

void AddBenchLinkVerb(CLI::App* bench) {
  auto opt = std::make_shared<LinkBenchOptions>();
  auto* verb = bench->add_subcommand("link", "The whole task over the remote link on loopback against added latency: "
                                             "success and agreement with the in-process run");
  verb->add_option("--scenario", opt->scenario, "Scene (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--targets", opt->targets, "Tray labels in order, comma-separated (default F)");
  verb->add_option("--seed", opt->seed, "First seed (default 1)");
  verb->add_option("--seeds", opt->seeds, "How many seeds (default 20)");
  verb->add_option("--latency-ms", opt->latencies_ms, "Added one-way latencies, comma-separated (default 0,10,20,50; 0: direct)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  verb->add_option("--jitter-ms", opt->jitter_ms, "Uniform jitter on top of each non-zero latency (default 5)")->check(CLI::NonNegativeNumber);
  verb->add_option("--loss", opt->loss, "Probability a message waits a 200 ms retransmission (default 0)")->check(CLI::Range(0.0, 1.0));
  AddPlanningBudgetOptions(verb, &opt->planning_budget);
  verb->add_option("--out", opt->out, "Folder for runs.jsonl (as runs finish), link.json and each link run's logs (link_seedS_Lms.log)");
  verb->callback([opt] { RunLinkBench(*opt); });
}

}  // namespace restock
