#include "core/common/file_bytes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace restock {
namespace {

TEST(FileBytesTest, ReadsWholeFilesAndRefusesOnesOverTheLimit) {
  const std::string path = (std::filesystem::temp_directory_path() / "restock_bytes.bin").string();
  std::ofstream(path, std::ios::binary) << std::string("ab\0cd", 5);
  auto all = ReadFileBytes(path, 5);
  ASSERT_TRUE(all.ok()) << all.error().message;
  EXPECT_EQ(all.value(), std::string("ab\0cd", 5));
  auto over = ReadFileBytes(path, 4);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(over.error().message.find("is 5 bytes, over the limit of 4"), std::string::npos);
  auto missing = ReadFileBytes("/nonexistent/file", 100);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("/nonexistent/file"), std::string::npos);
}

}  // namespace
}  // namespace restock
