#include "core/common/printable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace restock {
namespace {

TEST(PrintableTest, KeepsPrintableTextAndEscapesTheRest) {
  EXPECT_EQ(Printable("WIDTH 640"), "WIDTH 640");
  EXPECT_EQ(Printable(std::string("a\0b\n\xff", 5)), "a\\x00b\\x0a\\xff");
  EXPECT_EQ(Printable("0123456789", 4), "0123...");
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string p = Printable(all, 256);
  EXPECT_TRUE(std::all_of(p.begin(), p.end(), [](char c) { return c >= 0x20 && c < 0x7f; }));
  EXPECT_EQ(p.size(), 95u + 4u * 161u);  // 95 printable bytes kept, 161 others as \xNN
}

}  // namespace
}  // namespace restock
