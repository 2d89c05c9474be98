// `restock regress`: a batch's success rates against a committed baseline (batch/regression.h),
// exit 1 on any significant regression; or, with --outcomes, every trial's outcome against the
// committed ones (batch/outcome_gate.h), exit 1 on any change. `--update` writes the file instead.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>

#include "batch/outcome_gate.h"
#include "batch/regression.h"
#include "batch/result_store.h"
#include "batch/build_info.h"
#include "cli/verbs.h"
#include "core/common/expected.h"

namespace restock {
namespace {

struct RegressOptions {
  std::string baseline, outcomes, dir;
  bool update = false, gate_timing = false;
  double alpha = 0.05;
};

// Every trial's outcome against the committed ones: any change fails, naming the trial.
void RegressExactly(const RegressOptions& o, const ResultStore& store, const std::vector<JobRow>& rows) {
  const TrialOutcomes got = OutcomesOf(rows);
  const std::string command = store.Meta("command").value_or("(not recorded)");
  if (o.update) {
    std::ofstream f(o.outcomes);
    if (!f) ThrowInvalid("regress: cannot write outcomes file '" + o.outcomes + "'");
    f << OutcomesJson(got, command, rows.front().version).dump(1) << "\n";
    std::cout << "regress: wrote " << o.outcomes << ": " << got.size() << " trial outcomes of `" << command << "`\n";
    return;
  }
  const std::vector<OutcomeChange> changes = CompareOutcomes(LoadOutcomes(o.outcomes), got);
  std::cout << "# restock regress --outcomes " << o.outcomes << " " << o.dir << "\n# batch `" << command << "`; "
            << MachineLine() << "\n";
  for (const OutcomeChange& c : changes)
    std::cout << "changed: " << c.trial << ": " << (c.expected.empty() ? "(not committed)" : c.expected) << " -> "
              << (c.got.empty() ? "(not in the batch)" : c.got) << "\n";
  std::cout << "regress: " << got.size() - std::min(got.size(), changes.size()) << " of " << got.size()
            << " trial outcomes as committed, " << changes.size() << " changed\n";
  if (!changes.empty()) throw CLI::RuntimeError(1);
}

void Regress(const RegressOptions& o) {
  if (o.baseline.empty() == o.outcomes.empty()) ThrowInvalid("regress: give one of --baseline and --outcomes");
  const ResultStore store = ResultStore::Open(o.dir, false);
  const std::vector<JobRow> rows = store.AllJobs();
  if (rows.empty()) ThrowInvalid("regress: batch '" + o.dir + "' has no finished job");
  if (!o.outcomes.empty()) return RegressExactly(o, store, rows);
  const std::vector<GroupCounts> groups = GroupTrials(rows);
  if (o.update) {
    Baseline b;
    b.command = store.Meta("command").value_or("(not recorded)");
    b.version = rows.front().version;
    b.machine = "host " + rows.front().host;  // where the batch ran, not where this command runs
    b.groups = groups;
    std::ofstream f(o.baseline);
    if (!f) ThrowInvalid("regress: cannot write baseline '" + o.baseline + "'");
    f << BaselineJson(b).dump(1) << "\n";
    std::cout << "regress: wrote " << o.baseline << ": " << groups.size() << " groups from " << rows.size()
              << " jobs of `" << b.command << "`\n";
    return;
  }
  const Baseline baseline = LoadBaseline(o.baseline);
  const RegressionReport report = CompareWithBaseline(baseline, groups, o.alpha);
  std::cout << "# restock regress --baseline " << o.baseline << " " << o.dir << "\n# baseline made by `"
            << baseline.command << "` (restock " << baseline.version << ", " << baseline.machine << ")\n# batch `"
            << store.Meta("command").value_or("(not recorded)") << "`; " << MachineLine() << "\n";
  PrintRegression(report, std::cout);
  const bool fail = report.any_regression || (o.gate_timing && report.any_slowdown);
  std::cout << (report.any_regression ? "regress: significant regression\n"
                                      : "regress: no significant regression\n");
  if (fail) throw CLI::RuntimeError(1);
}

}  // namespace

void AddRegressVerb(CLI::App& app) {
  auto o = std::make_shared<RegressOptions>();
  auto* verb = app.add_subcommand("regress", "Compare a batch's success rates per group with a baseline (one-sided "
                                             "Fisher exact tests, Holm-adjusted), or every trial's outcome with the "
                                             "committed ones (--outcomes); exit 1 on a regression or a changed outcome");
  verb->add_option("--baseline", o->baseline, "Baseline JSON (bench/baselines/NAME.json): success rates, statistically");
  verb->add_option("--outcomes", o->outcomes, "Committed trial outcomes (bench/baselines/ci_outcomes.json) of a "
                                              "fixed-seed batch: exit 1 on any changed outcome, naming the trial");
  verb->add_option("DIR", o->dir, "The batch folder")->required();
  verb->add_flag("--update", o->update, "Write the baseline or outcomes file from this batch instead of comparing");
  verb->add_option("--alpha", o->alpha, "Family-wise significance level (default 0.05)")->check(CLI::Range(1e-6, 0.5));
  verb->add_flag("--gate-timing", o->gate_timing, "Also exit 1 when a group's trials are significantly slower (only "
                                                  "meaningful when baseline and batch ran on the same machine)");
  verb->callback([o] { Regress(*o); });
}

}  // namespace restock
