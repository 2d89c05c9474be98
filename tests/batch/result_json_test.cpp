// The result JSON's wall_time section: what moves there, at which path, and back.
#include "batch/result_json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/expected.h"

namespace restock {
namespace {

using nlohmann::json;

TEST(ResultJsonTest, WallTimeKeysAreDurationsAndExecutionFacts) {
  for (const char* key : {"wall_s", "render_wall_s", "time_s", "time_s_median", "plan_time_s", "total_time_s",
                          "path_time_s_p95", "wall_s_mean",
                          "command", "machine", "host", "threads", "success_at_s", "hard_success_at_s"})
    EXPECT_TRUE(IsWallTimeKey(key)) << key;
  // Simulated time, trajectory durations and outcomes stay in the result.
  for (const char* key : {"sim_s", "duration_s", "start_s", "seed", "success_rate", "threads_per_job", "times",
                          "time_s_per_point", "jerk_mean"})
    EXPECT_FALSE(IsWallTimeKey(key)) << key;
}

// A run-like document: wall times at three depths, inside an array of targets.
TEST(ResultJsonTest, SeparatesAtTheSamePathsAndMergesBack) {
  const json doc = {{"seed", 7},
                    {"command", "restock run --threads 2"},
                    {"threads", 2},
                    {"targets",
                     {{{"label", "E"}, {"times", {{"plan", {{"wall_s", 0.5}, {"sim_s", 0.0}}}}}},
                      {{"label", "F"}}}},
                    {"time_s", {{"total", 3.2}}}};
  const json separated = SeparateWallTime(doc);
  const json expected_wall = {{"command", "restock run --threads 2"},
                              {"threads", 2},
                              {"targets", {{{"times", {{"plan", {{"wall_s", 0.5}}}}}}, nullptr}},
                              {"time_s", {{"total", 3.2}}}};
  EXPECT_EQ(separated["wall_time"], expected_wall);
  const json expected_rest = {{"seed", 7},
                              {"targets",
                               {{{"label", "E"}, {"times", {{"plan", {{"sim_s", 0.0}}}}}}, {{"label", "F"}}}}};
  json rest = separated;
  rest.erase("wall_time");
  EXPECT_EQ(rest, expected_rest);
  EXPECT_EQ(MergeWallTime(separated), doc);
}

TEST(ResultJsonTest, AnOutcomeOnlyDocumentGetsAnEmptySection) {
  const json separated = SeparateWallTime({{"success_rate", 0.5}});
  ASSERT_TRUE(separated.contains("wall_time"));
  EXPECT_TRUE(separated["wall_time"].is_object());
  EXPECT_TRUE(separated["wall_time"].empty());
}

TEST(ResultJsonTest, RefusesADocumentThatIsNotAnObjectOrHasASection) {
  EXPECT_THROW(SeparateWallTime(json::array({1, 2})), RestockError);
  EXPECT_THROW(SeparateWallTime({{"wall_time", 1}}), RestockError);
}

TEST(ResultJsonTest, WritesTheSeparatedDocumentAndNamesAnUnwritablePath) {
  const auto path = std::filesystem::temp_directory_path() / "restock_result_json_test.json";
  WriteResultJson(path, {{"seed", 1}, {"wall_s", 2.0}});
  std::ifstream in(path);
  const json read = json::parse(in);
  EXPECT_EQ(read["seed"], 1);
  EXPECT_EQ(read["wall_time"]["wall_s"], 2.0);
  EXPECT_FALSE(read.contains("wall_s"));
  try {
    WriteResultJson("/nonexistent-folder/x.json", {{"seed", 1}});
    FAIL() << "wrote into a missing folder";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace restock
