#include "batch/outcome_gate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/expected.h"

namespace restock {
namespace {

JobRow Row(const std::string& verb, uint64_t seed, std::vector<std::pair<std::string, std::string>> trials,
           std::map<std::string, std::string> options = {}) {
  JobRow r;
  r.job = {verb, "/somewhere/scenes/default.yaml", seed, std::move(options)};
  r.version = "v-test";
  for (const auto& [target, cause] : trials) {
    TrialRow t;
    t.target = target;
    t.success = cause.empty();
    t.cause = cause;
    r.trials.push_back(t);
  }
  return r;
}

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path) << text;
  return path;
}

// Each trial is named by verb, scenario stem, seed, options and target, whatever the machine's paths.
TEST(OutcomeGateTest, TrialsAreNamedWithoutTheMachinesPaths) {
  const TrialOutcomes o = OutcomesOf({Row("plan", 1, {{"E", ""}}, {{"target", "E"}}),
                                      Row("run", 7, {{"E", "no_plan"}, {"F", ""}}, {{"video-fps", "0"}, {"targets", "E,F"}})});
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o.at("plan default s1 E"), "success");
  EXPECT_EQ(o.at("run default s7 video-fps=0 E"), "no_plan");
  EXPECT_EQ(o.at("run default s7 video-fps=0 F"), "success");
}

// One changed outcome, one trial gone and one new: each named, nothing else.
TEST(OutcomeGateTest, EveryChangeIsNamed) {
  const TrialOutcomes committed = {{"plan default s1 E", "success"}, {"plan default s2 E", "success"},
                                   {"run default s7 E", "success"}};
  const TrialOutcomes batch = {{"plan default s1 E", "success"}, {"run default s7 E", "dropped"},
                               {"run default s8 E", "success"}};
  const std::vector<OutcomeChange> c = CompareOutcomes(committed, batch);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].trial, "plan default s2 E");
  EXPECT_EQ(c[0].got, "");
  EXPECT_EQ(c[1].trial, "run default s7 E");
  EXPECT_EQ(c[1].expected, "success");
  EXPECT_EQ(c[1].got, "dropped");
  EXPECT_EQ(c[2].trial, "run default s8 E");
  EXPECT_EQ(c[2].expected, "");
  EXPECT_TRUE(CompareOutcomes(committed, committed).empty());
}

TEST(OutcomeGateTest, FilesRoundTripAndBadOnesAreNamed) {
  const TrialOutcomes o = {{"plan default s1 E", "success"}, {"run default s7 E", "slipped"}};
  const std::string good = TempFile("outcomes.json", OutcomesJson(o, "restock batch run ...", "v1").dump(1));
  EXPECT_EQ(LoadOutcomes(good), o);
  auto error = [](const std::string& path) {
    try {
      LoadOutcomes(path);
    } catch (const RestockError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("/nonexistent/outcomes.json").find("'/nonexistent/outcomes.json' cannot be read"), std::string::npos);
  EXPECT_NE(error(TempFile("bad_format.json", R"({"format": "x", "outcomes": {}})")).find("format is not"), std::string::npos);
  EXPECT_NE(error(TempFile("bad_value.json", R"({"format": "restock-outcomes-1", "outcomes": {"plan default s1 E": 3}})"))
                .find("outcomes[\"plan default s1 E\"]"),
            std::string::npos);
  EXPECT_NE(error(TempFile("empty.json", R"({"format": "restock-outcomes-1", "outcomes": {}})")).find("no outcome"),
            std::string::npos);
  EXPECT_NE(error(TempFile("not_json2.json", "{")).find("not_json2.json"), std::string::npos);
}

}  // namespace
}  // namespace restock
