#include "batch/regression.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/common/expected.h"
#include "core/common/number_text.h"
#include "core/common/statistics.h"

namespace restock {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "restock-baseline-1";

json KeyJson(const GroupKey& k) {
  return {{"verb", k.verb}, {"scenario", k.scenario}, {"target", k.target}, {"planner", k.planner},
          {"controller", k.controller}, {"method", k.method}};
}

// A difference of rates in percentage points, without the % sign ("-12.5").
std::string Points(double v) { return Fixed(100 * v, 1); }

}  // namespace

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kRegression: return "SIGNIFICANT REGRESSION";
    case Verdict::kImprovement: return "significant improvement";
    case Verdict::kNoEvidence: return "no evidence";
    case Verdict::kNotInBatch: return "not in this batch";
    case Verdict::kNotInBaseline: return "new group (no baseline)";
  }
  return "?";
}

json BaselineJson(const Baseline& b) {
  json groups = json::array();
  for (const GroupCounts& g : b.groups) {
    json e = KeyJson(g.key);
    e["successes"] = g.successes;
    e["trials"] = g.trials;
    e["causes"] = g.causes;
    e["wall_s"] = g.wall_s;
    groups.push_back(e);
  }
  return {{"format", kFormat}, {"command", b.command}, {"version", b.version}, {"machine", b.machine},
          {"groups", groups}};
}

Baseline LoadBaseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RestockError(MakeError(ErrorCode::kNotFound, "baseline '" + path + "' cannot be read"));
  Baseline b;
  std::string field = "(the file)";
  try {
    const json j = json::parse(in);
    field = "format";
    if (j.at("format") != kFormat) ThrowInvalid("baseline '" + path + "': format is not " + std::string(kFormat));
    field = "command";
    b.command = j.at("command").get<std::string>();
    b.version = j.value("version", "");
    b.machine = j.value("machine", "");
    const json& groups = j.at("groups");
    for (size_t i = 0; i < groups.size(); ++i) {
      field = "groups[" + std::to_string(i) + "]";
      const json& e = groups[i];
      GroupCounts g;
      g.key = {e.at("verb"), e.at("scenario"), e.at("target"), e.at("planner"), e.at("controller"), e.at("method")};
      g.successes = e.at("successes").get<int>();
      g.trials = e.at("trials").get<int>();
      g.causes = e.value("causes", std::map<std::string, int>{});
      g.wall_s = e.value("wall_s", std::vector<double>{});
      if (g.trials < 1 || g.successes < 0 || g.successes > g.trials)
        ThrowInvalid("baseline '" + path + "': " + field + " has " + std::to_string(g.successes) + " successes of " +
                     std::to_string(g.trials));
      b.groups.push_back(g);
    }
  } catch (const json::exception& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, "baseline '" + path + "': field " + field + ": " + e.what()));
  }
  return b;
}

RegressionReport CompareWithBaseline(const Baseline& baseline, const std::vector<GroupCounts>& current, double alpha) {
  RegressionReport report;
  report.alpha = alpha;
  std::map<GroupKey, const GroupCounts*> now;
  for (const GroupCounts& g : current) now[g.key] = &g;
  std::map<GroupKey, const GroupCounts*> base;
  for (const GroupCounts& g : baseline.groups) base[g.key] = &g;
  std::vector<size_t> compared;
  std::vector<double> p_lower, p_higher, p_slower;
  for (const GroupCounts& b : baseline.groups) {
    RegressionRow row;
    row.key = b.key;
    row.base_successes = b.successes;
    row.base_trials = b.trials;
    row.base_median_s = Summarize(b.wall_s).median;
    const auto n = now.find(b.key);
    if (n == now.end()) {
      row.verdict = Verdict::kNotInBatch;
      report.rows.push_back(row);
      continue;
    }
    const GroupCounts& c = *n->second;
    row.new_successes = c.successes;
    row.new_trials = c.trials;
    row.new_median_s = Summarize(c.wall_s).median;
    row.difference = NewcombeDifference(c.successes, c.trials, b.successes, b.trials);
    p_lower.push_back(FisherOneSided(c.successes, c.trials, b.successes, b.trials, true));
    p_higher.push_back(FisherOneSided(c.successes, c.trials, b.successes, b.trials, false));
    p_slower.push_back(b.wall_s.empty() || c.wall_s.empty() ? 1.0 : MannWhitneyGreater(c.wall_s, b.wall_s).p);
    compared.push_back(report.rows.size());
    report.rows.push_back(row);
  }
  const auto lower = HolmAdjusted(p_lower), higher = HolmAdjusted(p_higher), slower = HolmAdjusted(p_slower);
  for (size_t i = 0; i < compared.size(); ++i) {
    RegressionRow& row = report.rows[compared[i]];
    row.p_lower = lower[i];
    row.p_higher = higher[i];
    row.p_slower = slower[i];
    row.verdict = lower[i] < alpha ? Verdict::kRegression : higher[i] < alpha ? Verdict::kImprovement
                                                                               : Verdict::kNoEvidence;
    row.slower = slower[i] < alpha;
    row.smallest_flagged_drop = SmallestFlaggedDrop(row.base_successes, row.base_trials, row.new_trials,
                                                    alpha / static_cast<double>(compared.size()));
    report.unflaggable += std::isnan(row.smallest_flagged_drop);
    report.any_regression = report.any_regression || row.verdict == Verdict::kRegression;
    report.any_slowdown = report.any_slowdown || row.slower;
  }
  for (const GroupCounts& c : current)
    if (!base.count(c.key)) {
      RegressionRow row;
      row.key = c.key;
      row.new_successes = c.successes;
      row.new_trials = c.trials;
      row.new_median_s = Summarize(c.wall_s).median;
      row.verdict = Verdict::kNotInBaseline;
      report.rows.push_back(row);
    }
  return report;
}

double SmallestFlaggedDrop(int s_base, int n_base, int n_new, double threshold) {
  if (n_base <= 0 || n_new <= 0) return std::nan("");
  for (int k = n_new; k >= 0; --k)
    if (FisherOneSided(k, n_new, s_base, n_base, true) < threshold) return 1.0 * s_base / n_base - 1.0 * k / n_new;
  return std::nan("");
}

void PrintRegression(const RegressionReport& r, std::ostream& out) {
  int width = 8;
  for (const RegressionRow& row : r.rows) width = std::max(width, static_cast<int>(GroupLabel(row.key).size()) + 2);
  out << "# one-sided Fisher exact tests at alpha " << r.alpha << ", Holm-adjusted over " << r.rows.size()
      << " groups; difference = new - baseline with Newcombe's 95% interval\n";
  out << std::left << std::setw(width) << "group" << std::right << std::setw(14) << "baseline" << std::setw(14) << "new"
      << std::setw(24) << "difference [95% CI]" << std::setw(10) << "p lower" << std::setw(10) << "p higher"
      << std::setw(16) << "flags a drop of" << "  verdict\n";
  for (const RegressionRow& row : r.rows) {
    std::ostringstream base, now, diff;
    if (row.base_trials) base << row.base_successes << "/" << row.base_trials << " " << Percent(1.0 * row.base_successes / row.base_trials);
    if (row.new_trials) now << row.new_successes << "/" << row.new_trials << " " << Percent(1.0 * row.new_successes / row.new_trials);
    const bool compared = row.base_trials && row.new_trials;
    if (compared)
      diff << Points(1.0 * row.new_successes / row.new_trials - 1.0 * row.base_successes / row.base_trials) << " ["
           << Points(row.difference.lo) << ", " << Points(row.difference.hi) << "]";
    out << std::left << std::setw(width) << GroupLabel(row.key) << std::right << std::setw(14) << base.str()
        << std::setw(14) << now.str() << std::setw(24) << diff.str() << std::fixed << std::setprecision(4);
    if (compared) out << std::setw(10) << row.p_lower << std::setw(10) << row.p_higher;
    else out << std::setw(10) << "" << std::setw(10) << "";
    std::string flags;
    if (compared) flags = std::isnan(row.smallest_flagged_drop) ? "none" : ">= " + Percent(row.smallest_flagged_drop);
    out << std::setw(16) << flags << "  " << ToString(row.verdict)
        << (compared && std::isnan(row.smallest_flagged_drop) ? " (too few trials to flag any drop)" : "") << "\n";
  }
  if (r.unflaggable > 0)
    out << "# " << r.unflaggable << " group(s) have too few trials for any drop, even to 0 successes, to be "
           "significant: this gate cannot fail on them (an exact outcome gate can: restock regress --outcomes)\n";
  out << "\n# wall time per trial: one-sided Mann-Whitney rank test (new slower), Holm-adjusted; machines differ, so "
         "this gates only with --gate-timing\n";
  out << std::left << std::setw(width) << "group" << std::right << std::setw(14) << "baseline med" << std::setw(14)
      << "new med" << std::setw(10) << "ratio" << std::setw(10) << "p slower" << "\n";
  for (const RegressionRow& row : r.rows) {
    if (!row.base_trials || !row.new_trials) continue;
    out << std::left << std::setw(width) << GroupLabel(row.key) << std::right << std::fixed << std::setprecision(3)
        << std::setw(13) << row.base_median_s << "s" << std::setw(13) << row.new_median_s << "s" << std::setw(10)
        << (row.base_median_s > 0 ? row.new_median_s / row.base_median_s : 0) << std::setw(10) << row.p_slower
        << (row.slower ? "  significantly slower" : "") << "\n";
  }
}

}  // namespace restock
