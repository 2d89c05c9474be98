#include "bench/common/markdown_table.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/common/expected.h"

namespace restock {
namespace {

TEST(MarkdownTableTest, PrintsTheHeaderTheRuleAndEachRow) {
  MarkdownTable table{{"planner", "success"}, {{"STOMP", Percent(0.955)}, {"RRTConnect", Percent(1.0 / 3)}}};
  std::ostringstream out;
  PrintTable(out, table);
  EXPECT_EQ(out.str(), "| planner | success |\n|---|---|\n| STOMP | 95.5% |\n| RRTConnect | 33.3% |\n");
}

TEST(MarkdownTableTest, ARowOfAnotherWidthIsRefusedWithBothCounts) {
  MarkdownTable table{{"a", "b", "c"}, {{"x", "1"}}};
  std::ostringstream out;
  try {
    PrintTable(out, table);
    FAIL() << "a short row printed";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("2 cells for 3 columns (first cell 'x')"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(out.str().empty());  // nothing half-printed
}

}  // namespace
}  // namespace restock
