// `restock report`: a batch's self-contained report.html (batch/html_report.h), with the
// regression table when a baseline is given.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "batch/html_report.h"
#include "batch/regression.h"
#include "batch/result_store.h"
#include "batch/build_info.h"
#include "cli/verbs.h"
#include "core/common/expected.h"

namespace restock {
namespace {

struct ReportOptions {
  std::string dir, baseline, output;
};

void Report(const ReportOptions& o) {
  const ResultStore store = ResultStore::Open(o.dir, false);
  ReportInput in;
  in.batch_dir = o.dir;
  in.jobs = store.AllJobs();
  const auto jobs = store.Jobs();
  in.jobs_in_batch = jobs ? jobs->size() : in.jobs.size();
  in.command = store.Meta("command").value_or("(command not recorded)");
  in.generated_by = "restock report " + o.dir + (o.baseline.empty() ? "" : " --baseline " + o.baseline) + "; " +
                    MachineLine();
  if (!o.baseline.empty()) {
    in.regression = CompareWithBaseline(LoadBaseline(o.baseline), GroupTrials(in.jobs));
    in.baseline_file = o.baseline;
  }
  const std::string path = o.output.empty() ? (std::filesystem::path(o.dir) / "report.html").string() : o.output;
  std::ofstream f(path);
  if (!f) ThrowInvalid("report: cannot write '" + path + "'");
  f << HtmlReport(in);
  std::cout << "report: wrote " << path << " (" << in.jobs.size() << " jobs)\n";
}

}  // namespace

void AddReportVerb(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* verb = app.add_subcommand("report", "Write a batch's self-contained report.html: success rates with intervals, "
                                            "failure causes, times, the regression table, failed jobs' pictures");
  verb->add_option("DIR", o->dir, "The batch folder")->required();
  verb->add_option("--baseline", o->baseline, "A baseline JSON to add the regression table")->check(CLI::ExistingFile);
  verb->add_option("--output", o->output, "The HTML file (default DIR/report.html; its links are relative to DIR)");
  verb->callback([o] { Report(*o); });
}

}  // namespace restock
