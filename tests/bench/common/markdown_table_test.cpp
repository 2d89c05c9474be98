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

TEST(MarkdownTableTest, NumbersHaveTheirDecimals) {
  EXPECT_EQ(Fixed(2.0 / 3, 3), "0.667");
  EXPECT_EQ(Fixed(12.5, 0), "12");  // round half to even, as printf
  EXPECT_EQ(Fixed(-0.04, 1), "-0.0");
  EXPECT_EQ(Percent(0.125), "12.5%");
  EXPECT_EQ(Percent(1, 0), "100%");
}

}  // namespace
}  // namespace restock
