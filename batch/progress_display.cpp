#include "batch/progress_display.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace restock {

std::string DurationText(double s) {
  std::ostringstream t;
  t << std::fixed << std::setprecision(s < 60 ? 0 : s < 3600 ? 0 : 1);
  if (s < 60) t << s << " s";
  else if (s < 3600) t << s / 60 << " min";
  else t << s / 3600 << " h";
  return t.str();
}

ProgressDisplay::ProgressDisplay(std::ostream& out, bool terminal, double interval_s, size_t earlier,
                                 size_t batch_total)
    : out_(out), terminal_(terminal), interval_s_(interval_s), earlier_(earlier), batch_total_(batch_total),
      start_(std::chrono::steady_clock::now()), last_line_(start_) {}

std::string ProgressDisplay::Line(const RunnerProgress& p, double elapsed_s, bool with_bar) const {
  const size_t ended = p.done + p.failed, finished = earlier_ + ended;
  std::ostringstream line;
  if (with_bar) {
    constexpr int kWidth = 30;
    const int filled = batch_total_ ? static_cast<int>(kWidth * finished / batch_total_) : kWidth;
    line << "[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] ";
  }
  line << finished << "/" << batch_total_ << " finished (" << p.done << " done, " << p.failed << " failed";
  if (earlier_) line << ", " << earlier_ << " before this run";
  line << "), " << p.running << " running";
  if (ended > 0 && elapsed_s > 0) {
    const double rate = ended / elapsed_s;
    line << ", " << std::fixed << std::setprecision(rate * 60 < 10 ? 1 : 0) << rate * 60 << " jobs/min, ETA "
         << DurationText((p.total - ended) / rate);
  }
  return line.str();
}

void ProgressDisplay::Update(const RunnerProgress& p) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (terminal_) {
    const std::string line = Line(p, elapsed, true);
    if (line == last_) return;
    // Pad over the previous line's tail when the new one is shorter.
    out_ << "\r" << line << std::string(last_.size() > line.size() ? last_.size() - line.size() : 0, ' ') << std::flush;
    last_ = line;
    return;
  }
  if (std::chrono::duration<double>(now - last_line_).count() < interval_s_) return;
  last_line_ = now;
  out_ << "batch: " << Line(p, elapsed, false) << "\n" << std::flush;
}

void ProgressDisplay::Finish(const RunnerProgress& p) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) out_ << "\r" << Line(p, elapsed, true) << "\n";
  out_ << "batch: " << p.done + p.failed << " jobs ran in " << DurationText(elapsed) << " (" << p.done << " done, "
       << p.failed << " failed)\n" << std::flush;
}

}  // namespace restock
