#include "bench/common/bench_output.h"

#include <gtest/gtest.h>

#include <sstream>

#include "batch/build_info.h"

namespace restock {
namespace {

TEST(BenchOutputTest, TheHeaderGivesTheCommandTheNotesAndTheMachine) {
  std::ostringstream out;
  PrintBenchHeader(out, "restock bench grasp --trials 2", "scene s.yaml", {"2 trials"});
  EXPECT_EQ(out.str(), "# restock bench grasp --trials 2\n# 2 trials\n# " + MachineLine() + "; scene s.yaml\n");
  EXPECT_NE(MachineLine().find("restock " + RestockVersion()), std::string::npos);
  const nlohmann::json summary = BenchSummary("restock bench grasp");
  EXPECT_EQ(summary["command"], "restock bench grasp");
  EXPECT_EQ(summary["machine"], MachineLine());
}

TEST(BenchOutputTest, OptionsAreWrittenAsTheyWouldBeTyped) {
  EXPECT_EQ(PlanningBudgetArguments({150000, 0}), " --planning-queries 150000");
  EXPECT_EQ(PlanningBudgetArguments({0, 2.5}), " --planning-time-s 2.5");
  EXPECT_EQ(PlanningBudgetArguments({10, 1}), " --planning-queries 10 --planning-time-s 1");
}

}  // namespace
}  // namespace restock
