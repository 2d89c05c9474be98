// The batch's progress on stdout: a bar redrawn in place on a terminal; plain lines every so
// often otherwise (CI logs, files), so a log never fills with carriage returns.
#pragma once

#include <chrono>
#include <ostream>
#include <string>

#include "batch/job_runner.h"

namespace restock {

class ProgressDisplay {
 public:
  /// `terminal`: redraw one line; otherwise a line every `interval_s`. `earlier` jobs were
  /// finished by runs before this one (a resume) and count towards the whole batch.
  ProgressDisplay(std::ostream& out, bool terminal, double interval_s, size_t earlier, size_t batch_total);

  void Update(const RunnerProgress& p);
  /// The closing line, always printed.
  void Finish(const RunnerProgress& p);

  /// "[#######.....] 12/40 done, 1 failed, 2 running, 3.1 jobs/min, ETA 9 min": one line of it.
  std::string Line(const RunnerProgress& p, double elapsed_s, bool with_bar) const;

 private:
  std::ostream& out_;
  bool terminal_;
  double interval_s_;
  size_t earlier_, batch_total_;
  std::chrono::steady_clock::time_point start_, last_line_;
  std::string last_;
};

/// "45 s", "12 min", "3.2 h".
std::string DurationText(double seconds);

}  // namespace restock
