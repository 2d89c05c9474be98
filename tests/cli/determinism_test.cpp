// Determinism as a tested guarantee: every verb, run twice on the same scenario and seed, in two
// processes, once with one OpenMP thread and once with two, writes byte-identical result JSON
// apart from its `wall_time` section (batch/result_json.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/build_paths.h"
#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::FreshTempDir;
using restock::testing::RunRestock;
using restock::testing::Slurp;

/// A short run of one verb: its arguments (without --threads and --out) and the files it writes
/// that must not change, relative to --out. In the arguments `{json}` becomes a file in --out (for
/// the bench verbs' --json) and `{root}` the repository.
struct VerbCase {
  std::string name;
  std::string args;
  std::vector<std::string> results;  // JSON: compared without wall_time
  std::vector<std::string> data;     // other files: compared byte for byte
};

std::ostream& operator<<(std::ostream& os, const VerbCase& c) { return os << c.name; }

std::string Expand(std::string args, const fs::path& out) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{json}", (out / "result.json").string()},
                                   {"{root}", restock::testing::SourceDir()}}) {
    const auto at = args.find(key);
    if (at != std::string::npos) args.replace(at, key.size(), value);
  }
  return args;
}

// The document's bytes less the wall_time section, and a check that the section is there.
std::string OutcomeBytes(const fs::path& file) {
  auto j = nlohmann::json::parse(Slurp(file));
  EXPECT_TRUE(j.contains("wall_time") && j["wall_time"].is_object()) << file;
  j.erase("wall_time");
  EXPECT_FALSE(j.empty()) << file;
  return j.dump(2);
}

class DeterminismTest : public ::testing::TestWithParam<VerbCase> {};

TEST_P(DeterminismTest, OneOrTwoThreadsInTwoProcessesGiveTheSameResult) {
  const VerbCase& c = GetParam();
  fs::path out[2];
  for (int threads : {1, 2}) {
    out[threads - 1] = FreshTempDir("restock_determinism_" + c.name + "_" + std::to_string(threads));
    fs::create_directories(out[threads - 1]);
    const std::string log = out[threads - 1].string() + ".log";
    ASSERT_EQ(RunRestock(Expand(c.args, out[threads - 1]) + " --threads " + std::to_string(threads) + " --out " +
                             out[threads - 1].string(),
                         log),
              0)
        << Slurp(log);
  }
  for (const std::string& f : c.results) {
    ASSERT_TRUE(fs::exists(out[0] / f) && fs::exists(out[1] / f)) << f;
    EXPECT_EQ(OutcomeBytes(out[0] / f), OutcomeBytes(out[1] / f)) << f;
    const auto wall = nlohmann::json::parse(Slurp(out[1] / f))["wall_time"];
    if (wall.contains("threads")) {
      EXPECT_EQ(wall["threads"], 2) << f;  // the option took effect
    }
  }
  for (const std::string& f : c.data) {
    ASSERT_TRUE(fs::exists(out[0] / f)) << f;
    EXPECT_TRUE(Slurp(out[0] / f) == Slurp(out[1] / f)) << f << " differs";
  }
}

// Short runs: each verb on the default scene or its own bench scene, one target or one trial.
INSTANTIATE_TEST_SUITE_P(
    Verbs, DeterminismTest,
    ::testing::Values(
        VerbCase{"render", "render --seed 7", {"scene.json"}, {"cloud_tray_base.pcd", "cloud_workspace_camera.pcd"}},
        VerbCase{"recognize_fast", "recognize --target F --method fast", {"result.json"}, {}},
        VerbCase{"recognize_paper", "recognize --target F --method paper", {"result.json"}, {}},
        VerbCase{"plan", "plan --target F", {"plan.json"}, {"trajectory.csv"}},
        VerbCase{"run", "run --targets F --seed 7 --video-fps 0", {"result.json"}, {}},
        VerbCase{"bench_recognition", "bench recognition --set 1 --scenario {root}/scenes/bench_set1_easy.yaml --scenes 1 --method fast --present-only --json {json}",
                 {"result.json"}, {}},
        VerbCase{"bench_planning", "bench planning --trials 1 --planners STOMP,RRTConnect --budgets 5 --json {json}",
                 {"result.json"}, {}},
        VerbCase{"bench_grasp", "bench grasp --products F --trials 1 --json {json}", {"result.json"}, {}},
        VerbCase{"bench_reactive", "bench reactive --trials 1 --json {json}", {"result.json"}, {}},
        VerbCase{"bench_task", "bench task --scenes 1 --targets F --json {json}", {"result.json"}, {}}),
    [](const ::testing::TestParamInfo<VerbCase>& info) { return info.param.name; });

}  // namespace
