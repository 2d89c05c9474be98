#include "batch/batch_commands.h"

#include <gtest/gtest.h>

#include "core/common/expected.h"

namespace restock {
namespace {

TEST(BatchCommandsTest, AShardIsIOfK) {
  EXPECT_EQ(ParseShard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(ParseShard("3/4"), std::make_pair(3, 4));
  for (const char* bad : {"4/4", "-1/4", "1/0", "1", "a/b", "", "/3"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const RestockError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(BatchCommandsTest, ExportWantsExactlyOneFormat) {
  for (const auto& [csv, jsonl] : {std::pair{true, true}, std::pair{false, false}}) {
    try {
      ExportBatch(::testing::TempDir(), csv, jsonl, "");
      ADD_FAILURE() << "exported with csv " << csv << ", jsonl " << jsonl;
    } catch (const RestockError& e) {
      EXPECT_NE(std::string(e.what()).find("exactly one of --csv and --jsonl"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace restock
