#include "bench/common/json_lines.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/expected.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

TEST(JsonLinesTest, EachRecordIsOneLineOnDiskAsSoonAsItIsAppended) {
  const fs::path dir = fs::temp_directory_path() / "restock_json_lines" / "nested";
  fs::remove_all(dir.parent_path());
  JsonLines log(dir.string(), "runs.jsonl");
  log.Append({{"seed", 1}, {"success", true}});
  // Read while the file is still open: a kill now would keep the first record.
  std::ifstream early(dir / "runs.jsonl");
  std::string first;
  ASSERT_TRUE(std::getline(early, first));
  EXPECT_EQ(nlohmann::json::parse(first), (nlohmann::json{{"seed", 1}, {"success", true}}));
  log.Append({{"seed", 2}, {"note", "two\nlines"}});
  std::ifstream in(dir / "runs.jsonl");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 2u);  // the newline inside a string stays escaped
  EXPECT_EQ(nlohmann::json::parse(lines[1])["note"], "two\nlines");
}

TEST(JsonLinesTest, WithoutAFolderNothingIsWritten) {
  JsonLines none;
  EXPECT_NO_THROW(none.Append({{"seed", 1}}));
}

TEST(JsonLinesTest, AnUnwritableFileIsNamed) {
  const fs::path dir = fs::temp_directory_path() / "restock_json_lines_dir";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs.jsonl");  // a folder where the file should go
  try {
    JsonLines log(dir.string(), "runs.jsonl");
    FAIL() << "opened a folder as a file";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "runs.jsonl").string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace restock
