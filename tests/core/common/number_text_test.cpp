#include "core/common/number_text.h"

#include <gtest/gtest.h>

namespace restock {
namespace {

TEST(NumberTextTest, NumbersHaveTheirDecimals) {
  EXPECT_EQ(Fixed(2.0 / 3, 3), "0.667");
  EXPECT_EQ(Fixed(12.5, 0), "12");  // round half to even, as printf
  EXPECT_EQ(Fixed(-0.04, 1), "-0.0");
  EXPECT_EQ(Percent(0.125), "12.5%");
  EXPECT_EQ(Percent(1, 0), "100%");
}

TEST(NumberTextTest, ListsAreWrittenAsTypedAndReadBack) {
  EXPECT_EQ(CommaList(std::vector<std::string>{"E", "F"}), "E,F");
  EXPECT_EQ(CommaList(std::vector<double>{0.1, 5}), "0.1,5");
  EXPECT_EQ(CommaList(std::vector<std::string>{}), "");
  EXPECT_EQ(SplitCommaList("E,F,,K,"), (std::vector<std::string>{"E", "F", "K"}));
  EXPECT_TRUE(SplitCommaList("").empty());
  EXPECT_EQ(SplitCommaList(CommaList(std::vector<std::string>{"I", "K"})), (std::vector<std::string>{"I", "K"}));
}

}  // namespace
}  // namespace restock
