#include "batch/html_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/common/number_text.h"
#include "batch/comparison_statistics.h"
#include "batch/trial_groups.h"
#include "core/common/statistics.h"
#include "core/viz/picture.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

constexpr int kChartWidth = 960, kLabelWidth = 330, kRowHeight = 24;

const char* kStyle = R"css(
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:24px auto;max-width:1100px;color:#1d2330;background:#fff}
h1{font-size:26px;margin-bottom:4px}h2{font-size:20px;margin-top:32px;border-bottom:1px solid #d5d9e0;padding-bottom:4px}
.summary{font-size:16px}.big{font-size:32px;font-weight:600}
table{border-collapse:collapse;margin:8px 0;font-size:13px}th,td{border:1px solid #d5d9e0;padding:3px 8px;text-align:right}
th{background:#eef1f5}td.l,th.l{text-align:left}
.regression{background:#fbd5d5}.improvement{background:#d5f5dc}.muted{color:#6b7280}
.cards{display:flex;flex-wrap:wrap;gap:12px}.card{border:1px solid #d5d9e0;border-radius:6px;padding:8px;width:250px;font-size:12px}
.card img{width:234px;border:1px solid #eee}.card pre{white-space:pre-wrap;max-height:90px;overflow:auto;background:#f6f7f9;margin:4px 0}
svg text{font-family:system-ui,sans-serif;font-size:12px;fill:#1d2330}
footer{margin-top:40px;font-size:12px;color:#6b7280}
)css";

// Distinct, colour-blind-friendly colours (Okabe-Ito), for failure causes.
const char* CauseColour(size_t i) {
  static const char* palette[] = {"#D55E00", "#E69F00", "#56B4E9", "#009E73", "#F0E442",
                                  "#0072B2", "#CC79A7", "#999999", "#7F3C8D", "#11A579"};
  return palette[i % (sizeof palette / sizeof *palette)];
}


// A time with three significant figures in a unit that suits it.
std::string TimeText(double s) {
  const double v = s < 1e-3 ? s * 1e6 : s < 1 ? s * 1e3 : s;
  const char* unit = s < 1e-3 ? " us" : s < 1 ? " ms" : " s";
  return Fixed(v, v < 10 ? 2 : v < 100 ? 1 : 0) + unit;
}

// Success rates with their Wilson intervals, one bar per group.
std::string RateChart(const std::vector<GroupCounts>& groups) {
  const int plot = kChartWidth - kLabelWidth - 80;
  const int height = 30 + kRowHeight * static_cast<int>(groups.size()) + 24;
  std::ostringstream s;
  s << "<svg id=\"rate-chart\" role=\"img\" aria-label=\"success rate per group\" width=\"" << kChartWidth
    << "\" height=\"" << height << "\" viewBox=\"0 0 " << kChartWidth << " " << height << "\">";
  for (int pct = 0; pct <= 100; pct += 25) {
    const double x = kLabelWidth + plot * pct / 100.0;
    s << "<line x1=\"" << x << "\" y1=\"20\" x2=\"" << x << "\" y2=\"" << height - 22 << "\" stroke=\"#d5d9e0\"/>"
      << "<text x=\"" << x << "\" y=\"" << height - 6 << "\" text-anchor=\"middle\">" << pct << "%</text>";
  }
  for (size_t i = 0; i < groups.size(); ++i) {
    const GroupCounts& g = groups[i];
    const double rate = static_cast<double>(g.successes) / g.trials;
    const Interval ci = WilsonInterval(g.successes, g.trials);
    const double y = 24 + kRowHeight * static_cast<double>(i);
    const double x_lo = kLabelWidth + plot * ci.lo, x_hi = kLabelWidth + plot * ci.hi, mid = y + kRowHeight / 2.0 - 2;
    s << "<text x=\"" << kLabelWidth - 8 << "\" y=\"" << mid + 4 << "\" text-anchor=\"end\">"
      << EscapeHtml(GroupLabel(g.key)) << "</text>"
      << "<rect class=\"bar\" x=\"" << kLabelWidth << "\" y=\"" << y << "\" width=\"" << plot * rate << "\" height=\""
      << kRowHeight - 6 << "\" fill=\"#4C78A8\"><title>" << g.successes << " of " << g.trials << ", 95% CI "
      << Percent(ci.lo) << "-" << Percent(ci.hi) << "</title></rect>"
      << "<line x1=\"" << x_lo << "\" y1=\"" << mid << "\" x2=\"" << x_hi << "\" y2=\"" << mid
      << "\" stroke=\"#1d2330\" stroke-width=\"1.5\"/>";
    for (double x : {x_lo, x_hi})
      s << "<line x1=\"" << x << "\" y1=\"" << mid - 5 << "\" x2=\"" << x << "\" y2=\"" << mid + 5
        << "\" stroke=\"#1d2330\" stroke-width=\"1.5\"/>";
    s << "<text x=\"" << kLabelWidth + plot + 8 << "\" y=\"" << mid + 4 << "\">" << Percent(rate) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

// Each group's trials split by outcome: successes, then each failure cause, as stacked bars.
std::string CauseChart(const std::vector<GroupCounts>& groups, const std::vector<std::string>& causes) {
  const int plot = kChartWidth - kLabelWidth - 40;
  const int legend_rows = static_cast<int>((causes.size() + 1 + 4) / 5);
  const int height = 16 + kRowHeight * static_cast<int>(groups.size()) + 20 * legend_rows + 8;
  std::ostringstream s;
  s << "<svg id=\"cause-chart\" role=\"img\" aria-label=\"failure causes per group\" width=\"" << kChartWidth
    << "\" height=\"" << height << "\" viewBox=\"0 0 " << kChartWidth << " " << height << "\">";
  for (size_t i = 0; i < groups.size(); ++i) {
    const GroupCounts& g = groups[i];
    const double y = 10 + kRowHeight * static_cast<double>(i);
    s << "<text x=\"" << kLabelWidth - 8 << "\" y=\"" << y + 14 << "\" text-anchor=\"end\">"
      << EscapeHtml(GroupLabel(g.key)) << "</text>";
    double x = kLabelWidth;
    auto segment = [&](int count, const char* colour, const std::string& name) {
      if (count == 0) return;
      const double w = plot * static_cast<double>(count) / g.trials;
      s << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << kRowHeight - 6
        << "\" fill=\"" << colour << "\"><title>" << EscapeHtml(name) << ": " << count << "</title></rect>";
      x += w;
    };
    segment(g.successes, "#4C78A8", "success");
    for (size_t c = 0; c < causes.size(); ++c)
      segment(g.causes.count(causes[c]) ? g.causes.at(causes[c]) : 0, CauseColour(c), causes[c]);
  }
  const double legend_y = 14 + kRowHeight * static_cast<double>(groups.size());
  std::vector<std::pair<std::string, std::string>> legend = {{"success", "#4C78A8"}};
  for (size_t c = 0; c < causes.size(); ++c) legend.push_back({causes[c], CauseColour(c)});
  for (size_t k = 0; k < legend.size(); ++k) {
    const double x = kLabelWidth + 130.0 * (k % 5), y = legend_y + 20.0 * (k / 5);
    s << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"12\" height=\"12\" fill=\"" << legend[k].second
      << "\"/><text x=\"" << x + 16 << "\" y=\"" << y + 11 << "\">" << EscapeHtml(legend[k].first) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

// Box plots (min, quartiles, median, max) of each group's trial wall times; a log axis when
// they span more than a factor of 30.
std::string TimeChart(const std::vector<GroupCounts>& groups) {
  double lo = INFINITY, hi = 0;
  for (const GroupCounts& g : groups)
    for (double t : g.wall_s)
      if (t > 0) lo = std::min(lo, t), hi = std::max(hi, t);
  if (!(hi > 0)) return "<p class=\"muted\">No trial reported a wall time.</p>";
  const bool log_axis = hi / lo > 30;
  const double a = log_axis ? std::log10(lo) : 0, b = log_axis ? std::log10(hi) : hi * 1.05;
  const int plot = kChartWidth - kLabelWidth - 40;
  auto X = [&](double t) {
    const double v = log_axis ? std::log10(std::max(t, lo)) : t;
    return kLabelWidth + plot * (b > a ? (v - a) / (b - a) : 0.5);
  };
  const int height = 30 + kRowHeight * static_cast<int>(groups.size()) + 24;
  std::ostringstream s;
  s << "<svg id=\"time-chart\" role=\"img\" aria-label=\"wall time per trial\" width=\"" << kChartWidth
    << "\" height=\"" << height << "\" viewBox=\"0 0 " << kChartWidth << " " << height << "\">";
  for (int k = 0; k <= 4; ++k) {
    const double t = log_axis ? std::pow(10.0, a + (b - a) * k / 4) : b * k / 4;
    const double x = X(t);
    s << "<line x1=\"" << x << "\" y1=\"20\" x2=\"" << x << "\" y2=\"" << height - 22 << "\" stroke=\"#d5d9e0\"/>"
      << "<text x=\"" << x << "\" y=\"" << height - 6 << "\" text-anchor=\"middle\">"
      << TimeText(t) << "</text>";
  }
  for (size_t i = 0; i < groups.size(); ++i) {
    const GroupCounts& g = groups[i];
    std::vector<double> v = g.wall_s;
    std::sort(v.begin(), v.end());
    auto quantile = [&](double f) {
      const double at = f * (v.size() - 1);
      const size_t k = static_cast<size_t>(at);
      return v[k] + (at - k) * (v[std::min(k + 1, v.size() - 1)] - v[k]);
    };
    const double y = 24 + kRowHeight * static_cast<double>(i), mid = y + kRowHeight / 2.0 - 2;
    const double q1 = X(quantile(0.25)), q3 = X(quantile(0.75)), med = X(quantile(0.5));
    s << "<text x=\"" << kLabelWidth - 8 << "\" y=\"" << mid + 4 << "\" text-anchor=\"end\">"
      << EscapeHtml(GroupLabel(g.key)) << "</text>"
      << "<line x1=\"" << X(v.front()) << "\" y1=\"" << mid << "\" x2=\"" << X(v.back()) << "\" y2=\"" << mid
      << "\" stroke=\"#6b7280\"/>"
      << "<rect class=\"box\" x=\"" << q1 << "\" y=\"" << y << "\" width=\"" << std::max(1.0, q3 - q1) << "\" height=\""
      << kRowHeight - 6 << "\" fill=\"#9ecae9\" stroke=\"#4C78A8\"><title>median " << TimeText(quantile(0.5))
      << ", quartiles " << TimeText(quantile(0.25)) << " to " << TimeText(quantile(0.75)) << ", max "
      << TimeText(v.back()) << "</title></rect>"
      << "<line x1=\"" << med << "\" y1=\"" << y << "\" x2=\"" << med << "\" y2=\"" << y + kRowHeight - 6
      << "\" stroke=\"#1d2330\" stroke-width=\"2\"/>";
  }
  s << "</svg>";
  if (log_axis) s << "<p class=\"muted\">Logarithmic time axis.</p>";
  return s.str();
}

std::string RegressionTable(const RegressionReport& r, const std::string& baseline_file) {
  std::ostringstream s;
  s << "<p>Against <code>" << EscapeHtml(baseline_file) << "</code>: one-sided Fisher exact tests at alpha "
    << r.alpha << ", Holm-adjusted over the groups; the difference is new minus baseline with Newcombe's 95% "
                  "interval.</p><table id=\"regression-table\"><tr><th class=\"l\">group</th><th>baseline</th><th>new</th>"
                  "<th>difference [95% CI]</th><th>p lower</th><th>p higher</th><th>median time ratio</th>"
                  "<th class=\"l\">verdict</th></tr>";
  for (const RegressionRow& row : r.rows) {
    const bool compared = row.base_trials && row.new_trials;
    const char* cls = row.verdict == Verdict::kRegression ? " class=\"regression\""
                      : row.verdict == Verdict::kImprovement ? " class=\"improvement\"" : "";
    s << "<tr" << cls << "><td class=\"l\">" << EscapeHtml(GroupLabel(row.key)) << "</td><td>";
    if (row.base_trials) s << row.base_successes << "/" << row.base_trials;
    s << "</td><td>";
    if (row.new_trials) s << row.new_successes << "/" << row.new_trials;
    s << "</td><td>";
    if (compared)
      s << Percent(1.0 * row.new_successes / row.new_trials - 1.0 * row.base_successes / row.base_trials) << " ["
        << Percent(row.difference.lo) << ", " << Percent(row.difference.hi) << "]";
    s << "</td><td>" << (compared ? Fixed(row.p_lower, 4) : "") << "</td><td>"
      << (compared ? Fixed(row.p_higher, 4) : "") << "</td><td>"
      << (compared && row.base_median_s > 0 ? Fixed(row.new_median_s / row.base_median_s, 2) +
                                                  (row.slower ? " (slower)" : "") : "")
      << "</td><td class=\"l\">" << ToString(row.verdict) << "</td></tr>";
  }
  s << "</table>";
  return s.str();
}

// What a run's result.json says of a target's failure moment: what went wrong, and when run.mp4
// shows it (negative: no video). Empty where the job wrote no such record.
struct FailureMoment {
  std::string what;
  double video_t_s = -1;
};

FailureMoment ReadFailureMoment(const fs::path& job_dir, const std::string& target) {
  FailureMoment m;
  std::ifstream file(job_dir / "result.json");
  if (!file) return m;
  const nlohmann::json j = nlohmann::json::parse(file, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("failure_moments")) return m;
  const nlohmann::json& moments = j["failure_moments"];
  if (!moments.is_object() || !moments.contains(target) || !moments[target].is_object()) return m;
  const nlohmann::json& e = moments[target];
  if (e.contains("what") && e["what"].is_string()) m.what = e["what"].get<std::string>();
  if (e.contains("video_t_s") && e["video_t_s"].is_number()) m.video_t_s = e["video_t_s"].get<double>();
  return m;
}

// One picture of a card, inlined small and linked to the full file; nothing if it cannot be read.
std::string CardPicture(const ReportInput& in, const std::string& alt, const std::string& picture) {
  const auto img = ReadPng((fs::path(in.batch_dir) / picture).string());
  if (!img.ok()) return "";
  std::ostringstream s;
  s << "<a href=\"" << EscapeHtml(picture) << "\"><img alt=\"" << EscapeHtml(alt) << "\" src=\"data:image/png;base64,"
    << Base64(EncodePng(Downscaled(img.value(), 234))) << "\"></a><br>";
  return s.str();
}

// A failed trial's card: the job's workspace picture and, for a run's target, the picture of the
// moment its turn went wrong (failure_<target>.png) with what the judge had against it and a link
// to that moment in the run's video; each inlined and linked to the full picture, then the job's
// folder.
std::string FailureCard(const ReportInput& in, const JobRow& j, const TrialRow& t, bool with_picture) {
  std::ostringstream s;
  s << "<div class=\"card\"><b>" << EscapeHtml(j.id) << "</b><br>" << EscapeHtml(t.target.empty() ? "-" : t.target)
    << ": <b>" << EscapeHtml(t.cause) << "</b> (" << ToString(j.status);
  if (j.signal) s << ", signal " << j.signal;
  else if (j.exit_code) s << ", exit " << j.exit_code;
  s << ")<br>";
  if (with_picture && !j.thumbnail.empty()) s << CardPicture(in, j.id, j.thumbnail);
  const std::string moment = t.target.empty() ? "" : j.out_dir + "/failure_" + t.target + ".png";
  if (!moment.empty() && fs::exists(fs::path(in.batch_dir) / moment)) {
    const FailureMoment m = ReadFailureMoment(fs::path(in.batch_dir) / j.out_dir, t.target);
    if (with_picture) s << CardPicture(in, j.id + " " + t.target, moment);
    s << "the moment it went wrong" << (m.what.empty() ? "" : ": " + EscapeHtml(m.what));
    if (m.video_t_s >= 0)
      s << " (<a href=\"" << EscapeHtml(j.out_dir) << "/run.mp4#t=" << Fixed(m.video_t_s, 2) << "\">video at "
        << Fixed(m.video_t_s, 2) << " s</a>)";
    s << "<br>";
  }
  s << "<a href=\"" << EscapeHtml(j.out_dir) << "/\">pictures and logs</a>";
  if (!j.stderr_tail.empty()) {
    const std::string tail = j.stderr_tail.substr(j.stderr_tail.size() > 400 ? j.stderr_tail.size() - 400 : 0);
    s << "<pre>" << EscapeHtml(tail) << "</pre>";
  }
  s << "</div>";
  return s.str();
}

}  // namespace

std::string EscapeHtml(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += table[(v >> k) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string HtmlReport(const ReportInput& in) {
  const std::vector<GroupCounts> groups = GroupTrials(in.jobs);
  int successes = 0, trials = 0;
  std::map<std::string, int> by_status, cause_totals;
  for (const JobRow& j : in.jobs) ++by_status[ToString(j.status)];
  for (const GroupCounts& g : groups) {
    successes += g.successes;
    trials += g.trials;
    for (const auto& [c, n] : g.causes) cause_totals[c] += n;
  }
  std::vector<std::string> causes;
  for (const auto& [c, n] : cause_totals) causes.push_back(c);
  std::sort(causes.begin(), causes.end(), [&](const auto& a, const auto& b) { return cause_totals[a] > cause_totals[b]; });

  std::ostringstream h;
  h << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>restock batch report: "
    << EscapeHtml(in.batch_dir) << "</title><style>" << kStyle << "</style></head><body>";
  h << "<h1>restock batch report</h1><p class=\"muted\"><code>" << EscapeHtml(in.command) << "</code></p>";
  const Interval all = WilsonInterval(successes, trials);
  h << "<p class=\"summary\"><span class=\"big\" id=\"overall-rate\">" << (trials ? Percent(1.0 * successes / trials) : "-")
    << "</span> of " << trials << " trials succeeded (95% CI " << Percent(all.lo) << "-" << Percent(all.hi) << "); "
    << in.jobs.size() << " of " << in.jobs_in_batch << " jobs finished";
  for (const auto& [s, n] : by_status) h << ", " << n << " " << s;
  h << ".</p>";
  if (in.regression) {
    int reg = 0, imp = 0;
    for (const auto& r : in.regression->rows) {
      reg += r.verdict == Verdict::kRegression;
      imp += r.verdict == Verdict::kImprovement;
    }
    h << "<p class=\"summary " << (reg ? "regression" : "") << "\">Against the baseline: <b>" << reg
      << " significant regressions</b>, " << imp << " significant improvements (<a href=\"#regression\">table</a>).</p>";
  }
  if (trials == 0) h << "<p>No finished trial yet.</p>";
  else {
    h << "<h2 id=\"rates\">Success rate per group</h2><p class=\"muted\">Bars: the rate; whiskers: its 95% Wilson "
         "interval.</p>" << RateChart(groups);
    h << "<table id=\"rate-table\"><tr><th class=\"l\">group</th><th>trials</th><th>successes</th><th>rate</th>"
         "<th>95% CI</th></tr>";
    for (const GroupCounts& g : groups) {
      const Interval ci = WilsonInterval(g.successes, g.trials);
      h << "<tr><td class=\"l\">" << EscapeHtml(GroupLabel(g.key)) << "</td><td>" << g.trials << "</td><td>"
        << g.successes << "</td><td>" << Percent(1.0 * g.successes / g.trials) << "</td><td>" << Percent(ci.lo) << "-"
        << Percent(ci.hi) << "</td></tr>";
    }
    h << "</table>";
    h << "<h2 id=\"causes\">Failure causes</h2>" << CauseChart(groups, causes);
    h << "<table id=\"cause-table\"><tr><th class=\"l\">cause</th><th>trials</th></tr>";
    for (const std::string& c : causes) h << "<tr><td class=\"l\">" << EscapeHtml(c) << "</td><td>" << cause_totals[c] << "</td></tr>";
    h << "</table>";
    h << "<h2 id=\"times\">Wall time per trial</h2><p class=\"muted\">Whiskers: min to max; box: quartiles; line: "
         "median.</p>" << TimeChart(groups);
  }
  if (in.regression) h << "<h2 id=\"regression\">Regression against the baseline</h2>"
                       << RegressionTable(*in.regression, in.baseline_file);
  h << "<h2 id=\"failed\">Failed jobs and trials</h2>";
  size_t shown = 0, failed = 0;
  std::ostringstream cards;
  for (const JobRow& j : in.jobs)
    for (const TrialRow& t : j.trials) {
      if (t.success) continue;
      ++failed;
      cards << FailureCard(in, j, t, shown++ < in.max_thumbnails);
    }
  if (failed == 0) h << "<p>None.</p>";
  else h << "<p>" << failed << " failed trials" << (failed > in.max_thumbnails ? "; pictures for the first " +
                                                    std::to_string(in.max_thumbnails) : "") << ".</p><div class=\"cards\">"
         << cards.str() << "</div>";
  h << "<footer>" << EscapeHtml(in.generated_by) << "</footer></body></html>\n";
  return h.str();
}

}  // namespace restock
