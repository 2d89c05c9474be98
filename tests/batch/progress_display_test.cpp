#include "batch/progress_display.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace restock {
namespace {

// 12 of 40 finished at 3 jobs a minute leave 28 jobs: 9.3 minutes.
TEST(ProgressDisplayTest, TheLineCountsRateAndEta) {
  std::ostringstream out;
  const ProgressDisplay d(out, true, 30, 2, 40);
  RunnerProgress p;
  p.done = 9;
  p.failed = 1;
  p.running = 2;
  p.total = 38;  // this run's jobs: 40 less the 2 finished before
  const std::string line = d.Line(p, 200.0, true);
  EXPECT_NE(line.find("12/40 finished (9 done, 1 failed, 2 before this run), 2 running"), std::string::npos) << line;
  EXPECT_NE(line.find("3.0 jobs/min"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 9 min"), std::string::npos) << line;  // 28 jobs / (10 / 200 s) = 560 s
  EXPECT_EQ(line.rfind("[#########", 0), 0u) << line;               // 12/40 of 30 characters
}

// A terminal gets one line redrawn with \r; a log gets plain lines, no more often than asked.
TEST(ProgressDisplayTest, TerminalsRedrawAndLogsGetPeriodicLines) {
  RunnerProgress p;
  p.total = 5;
  std::ostringstream tty;
  ProgressDisplay on_tty(tty, true, 30, 0, 5);
  on_tty.Update(p);
  p.done = 1;
  on_tty.Update(p);
  const std::string drawn = tty.str();
  EXPECT_EQ(drawn.find('\n'), std::string::npos);
  EXPECT_EQ(std::count(drawn.begin(), drawn.end(), '\r'), 2);
  std::ostringstream log;
  ProgressDisplay on_log(log, false, 3600, 0, 5);
  for (int i = 0; i < 5; ++i) on_log.Update(p);
  EXPECT_EQ(log.str(), "");  // the first line is due an hour in
  on_log.Finish(p);
  EXPECT_EQ(log.str().find('\r'), std::string::npos);
  EXPECT_NE(log.str().find("1 jobs ran"), std::string::npos) << log.str();
}

}  // namespace
}  // namespace restock
