// Runs `restock run` as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::FreshTempDir;
using restock::testing::RunRestock;
using restock::testing::Slurp;

// F through the whole task on the default scene: result.json holds the target's record with a
// cause from the judge's list, its pose errors, slip, press and per-stage times, the totals and
// what reruns it; the pictures are written.
TEST(RunVerbTest, WritesTheRecordAndPictures) {
  const fs::path dir = FreshTempDir("restock_run_verb_test");
  ASSERT_EQ(RunRestock("run --targets F --video-fps 2 --out " + dir.string(), dir.string() + ".log"), 0)
      << Slurp(dir.string() + ".log");
  const auto j = nlohmann::json::parse(Slurp(dir / "result.json"));
  for (const char* key : {"version", "scenario", "seed", "options", "randomization", "faults", "calibration_error",
                          "totals"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"command", "machine", "threads"}) EXPECT_TRUE(j["wall_time"].contains(key)) << key;
  ASSERT_EQ(j["targets"].size(), 1u);
  const auto& t = j["targets"][0];
  EXPECT_EQ(t["label"], "F");
  const std::set<std::string> causes = {"none", "not_recognized", "not_localized", "no_grasp", "no_plan", "collision",
                                        "slipped", "dropped", "misplaced", "timeout", "link_lost"};
  EXPECT_TRUE(causes.count(t["cause"].get<std::string>())) << t["cause"];
  EXPECT_EQ(t["outcome"] == "success", t["cause"] == "none");
  for (const char* key : {"pose_error_at_grasp", "pose_error_at_place", "slip_mm", "peak_press_n", "place_point_base"})
    EXPECT_TRUE(t.contains(key)) << key;
  for (const char* stage : {"perceive", "map", "plan", "execute", "settle"}) {
    ASSERT_TRUE(t["times"].contains(stage)) << stage;
    EXPECT_GE(j["wall_time"]["targets"][0]["times"][stage]["wall_s"].get<double>(), 0.0);
  }
  EXPECT_GT(t["times"]["execute"]["sim_s"].get<double>(), 1.0);  // the five phases take seconds
  EXPECT_EQ(j["totals"]["targets"], 1);
  // The default budget is counted in work, and recorded with the work the planner did.
  EXPECT_EQ(j["options"]["planning_budget"]["kind"], "collision_queries");
  EXPECT_EQ(j["options"]["planning_budget"]["queries"], 150000);
  EXPECT_GT(t["planning"]["calls"].get<int>(), 0);
  EXPECT_GT(t["planning"]["queries"].get<int64_t>(), 0);
  for (const char* f : {"workspace_before.png", "workspace_after.png", "grasp_forces_F.png", "proximity_F.png",
                        "joints_F.png", "run.mp4"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // Two frames a simulated second of the executed motion.
  const double executed_s = t["times"]["execute"]["sim_s"].get<double>();
  EXPECT_NEAR(j["video"]["frames"].get<int>(), 2 * executed_s, 2.0);
  EXPECT_GT(fs::file_size(dir / "run.mp4"), 1000u);
}

// F pulled down 120 N mid-carry (three times what the pads hold): the run keeps the workspace
// picture of the first cycle the judge holds against the turn (failure_F.png, the product then
// still near the hand, so not the picture after the run), and result.json says when and what.
TEST(RunVerbTest, AFailedTurnKeepsThePictureOfTheMomentItWentWrong) {
  const fs::path dir = FreshTempDir("restock_run_verb_moment");
  const fs::path scene = dir.string() + "_scene.yaml";
  {
    std::ifstream in(restock::testing::SourceDir() + "/scenes/default.yaml");
    std::ofstream out(scene);
    out << in.rdbuf() << "\nfaults:\n"
        << "  - {type: pull, target: F, phase: manipulation, after_s: 1.0, force_n: [0, 0, -120], duration_s: 0.5}\n";
  }
  ASSERT_EQ(RunRestock("run --scenario " + scene.string() + " --targets F --video-fps 5 --out " + dir.string(),
                       dir.string() + ".log"), 0)
      << Slurp(dir.string() + ".log");
  const auto j = nlohmann::json::parse(Slurp(dir / "result.json"));
  ASSERT_EQ(j["targets"].size(), 1u);
  EXPECT_NE(j["targets"][0]["cause"], "none");
  ASSERT_TRUE(j["failure_moments"].contains("F")) << j["failure_moments"].dump();
  const auto& m = j["failure_moments"]["F"];
  EXPECT_EQ(m["file"], "failure_F.png");
  EXPECT_TRUE(m["what"].get<std::string>().rfind("slipped", 0) == 0 || m["what"].get<std::string>().rfind("press", 0) == 0)
      << m["what"];
  // After the pull began (1 s into the manipulation phase), and before the run's end.
  ASSERT_EQ(j["faults"]["fired"].size(), 1u);
  EXPECT_GE(m["sim_t_s"].get<double>(), j["faults"]["fired"][0]["at_s"].get<double>());
  ASSERT_TRUE(fs::exists(dir / "failure_F.png"));
  EXPECT_NE(Slurp(dir / "failure_F.png"), Slurp(dir / "workspace_after.png"));
  // Where run.mp4 shows it: one of its frames, after its first second (the pull came 1 s into the
  // carry, after the approach and the grasp).
  const double fps = j["video"]["fps"].get<double>();
  ASSERT_TRUE(m.contains("video_t_s")) << m.dump();
  EXPECT_GT(m["video_t_s"].get<double>(), 1.0);
  EXPECT_LE(m["video_t_s"].get<double>(), (j["video"]["frames"].get<double>() - 1) / fps + 1e-9);
}

// --planning-time-s alone makes the budget wall time (the query budget goes), and says so.
TEST(RunVerbTest, APlanningTimeAloneIsAWallTimeBudget) {
  const fs::path dir = FreshTempDir("restock_run_verb_wall");
  ASSERT_EQ(RunRestock("run --targets E --planning-time-s 0.05 --video-fps 0 --out " + dir.string(), dir.string() + ".log"), 0)
      << Slurp(dir.string() + ".log");
  const auto j = nlohmann::json::parse(Slurp(dir / "result.json"));
  const auto& b = j["options"]["planning_budget"];
  EXPECT_EQ(b["kind"], "wall_time");
  EXPECT_EQ(b["queries"], 0);
  EXPECT_DOUBLE_EQ(b["wall_limit_seconds"].get<double>(), 0.05);
  EXPECT_NE(j["wall_time"]["command"].get<std::string>().find("--planning-time-s 0.05"), std::string::npos);
}

TEST(RunVerbTest, AnUnknownTargetIsNamed) {
  const fs::path dir = FreshTempDir("restock_run_verb_bad");
  EXPECT_NE(RunRestock("run --targets Q --out " + dir.string(), dir.string() + ".log"), 0);
  EXPECT_NE(Slurp(dir.string() + ".log").find("'Q'"), std::string::npos) << Slurp(dir.string() + ".log");
}

}  // namespace

namespace {

// `restock bench task` on one scene with one target: its JSON summary, and the record
// in runs.jsonl as soon as the target's turn ended.
TEST(BenchTaskVerbTest, PrintsTable10AndWritesTheRecords) {
  const fs::path dir = FreshTempDir("restock_bench_task_test");
  const std::string json = (dir / "task.json").string();
  ASSERT_EQ(RunRestock("bench task --scenes 1 --targets K --seed 1 --json " + json + " --out " + dir.string(),
                       dir.string() + ".log"),
            0)
      << Slurp(dir.string() + ".log");
  const std::string printed = Slurp(dir.string() + ".log");
  EXPECT_NE(printed.find("| K | 1 | 0 |"), std::string::npos) << printed;
  const auto j = nlohmann::json::parse(Slurp(json));
  for (const char* key : {"success_rate", "not_recognized_rate", "not_localized_rate"}) {
    const double v = j["targets"]["K"][key].get<double>();
    EXPECT_TRUE(v == 0.0 || v == 1.0) << key << " " << v;  // one try: all or nothing
  }
  EXPECT_EQ(j["success_rate"], j["targets"]["K"]["success_rate"]);
  const auto& placement = j["wall_time"]["time_s"]["placement"];
  EXPECT_GT(placement["median"].get<double>(), 0.0);
  EXPECT_GE(placement["p95"].get<double>(), placement["median"].get<double>());
  std::ifstream runs(dir / "runs.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(runs, line));
  const auto record = nlohmann::json::parse(line);
  EXPECT_EQ(record["label"], "K");
  EXPECT_EQ(record["scene_seed"], 1);
  EXPECT_FALSE(std::getline(runs, line)) << "one target, one record";
}

// A backend that is not one is refused before anything runs; a cell that is not there is named.
TEST(RunVerbTest, BadBackendsAreNamed) {
  const fs::path dir = FreshTempDir("restock_run_backend_test");
  const std::string log = dir.string() + ".log";
  EXPECT_EQ(RunRestock("run --targets F --backend robot:1 --out " + dir.string(), log), 2);
  EXPECT_NE(Slurp(log).find("backend 'robot:1' is not 'sim' or 'remote://HOST:PORT[?sensors=HOST:PORT]'"), std::string::npos) << Slurp(log);
  EXPECT_EQ(RunRestock("run --targets F --backend remote://127.0.0.1:9 --out " + dir.string(), log), 2);  // nothing on 9
  EXPECT_NE(Slurp(log).find("backend remote://127.0.0.1:9: motion link: cannot connect to 127.0.0.1:9"), std::string::npos)
      << Slurp(log);
}

}  // namespace
