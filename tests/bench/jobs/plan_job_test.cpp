// Runs `restock plan` and `restock bench planning` as a user would.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::RunRestock;
using restock::testing::FreshTempDir;
using restock::testing::Slurp;

// F from the tray of the default scene to the shelf (its one feasible product there), planned
// with STOMP (RRTConnect's carry for this scene grazes the shelf between OMPL's sparse motion
// checks since the grasp went to F's middle; that is the planning benchmark's business): five
// phases in plan.json, the 50 Hz CSV continuous within the SIA5F's joint speed limits, and the
// pictures written.
TEST(PlanVerbTest, PlansTheFivePhasesFromThePerceivedPose) {
  const fs::path dir = FreshTempDir("restock_plan_verb_test");
  ASSERT_EQ(RunRestock("plan --target F --planner STOMP --out " + dir.string(), dir.string() + ".log"), 0)
      << Slurp(dir.string() + ".log");
  for (const char* f : {"trajectory.csv", "joints.png", "scene_path.png", "plan.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto plan = nlohmann::json::parse(Slurp(dir / "plan.json"));
  ASSERT_EQ(plan["phases"].size(), 5u);
  EXPECT_EQ(plan["phases"][0]["name"], "pre-grasp");
  EXPECT_EQ(plan["phases"][4]["name"], "retreat");
  EXPECT_DOUBLE_EQ(plan["period_s"].get<double>(), 0.02);
  for (const auto& p : plan["phases"]) EXPECT_GT(p["min_clearance_m"].get<double>(), 0.0) << p["name"];
  // The CSV: a header, then one row per 50 Hz sample with time, phase and 3 x 7 joint values.
  std::ifstream csv(dir / "trajectory.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("time_s,phase,q_S,q_L,q_E,q_U,q_R,q_B,q_T,qd_S", 0), 0u) << line;
  const double max_speed[7] = {3.4907, 3.4907, 3.4907, 3.4907, 3.4907, 4.0143, 6.1087};  // sia5f.xml
  std::vector<double> previous;
  size_t rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> q;
    std::getline(ss, cell, ',');
    EXPECT_NEAR(std::stod(cell), 0.02 * rows, 1e-9);
    std::getline(ss, cell, ',');
    for (int j = 0; j < 7 && std::getline(ss, cell, ','); ++j) q.push_back(std::stod(cell));
    ASSERT_EQ(q.size(), 7u);
    if (!previous.empty()) {
      for (int j = 0; j < 7; ++j) ASSERT_LE(std::abs(q[j] - previous[j]), max_speed[j] * 0.02 * 1.001) << "row " << rows;
    }
    previous = q;
    ++rows;
  }
  EXPECT_EQ(rows, plan["samples"].get<size_t>());
}

TEST(PlanVerbTest, BadTargetOrPlannerIsNamed) {
  const fs::path log = fs::temp_directory_path() / "restock_plan_verb_bad.log";
  EXPECT_EQ(RunRestock("plan --target F --planner RRTStar --out /tmp/restock_plan_bad", log), 2);
  EXPECT_NE(Slurp(log).find("'RRTStar' is not one of STOMP, BKPIECE"), std::string::npos) << Slurp(log);
  EXPECT_EQ(RunRestock("plan --target Z --out /tmp/restock_plan_bad", log), 2);
  EXPECT_NE(Slurp(log).find("'Z' is not a tray product"), std::string::npos) << Slurp(log);
}

// One trial of two planners: the JSON's planners map, the OMPL log OMPL's tools read, the chart.
TEST(PlanVerbTest, BenchPlanningWritesTheTablesOmplReads) {
  const fs::path dir = FreshTempDir("restock_bench_planning_test");
  ASSERT_EQ(RunRestock("bench planning --trials 1 --planners STOMP,RRTConnect --budgets 0.25,0.5 --json " +
                           (dir / "planning.json").string() + " --out " + dir.string(),
                       dir.string() + ".log"),
            0)
      << Slurp(dir.string() + ".log");
  const auto j = nlohmann::json::parse(Slurp(dir / "planning.json"));
  ASSERT_EQ(j["planners"].size(), 2u);
  for (const char* name : {"STOMP", "RRTConnect"}) {
    const auto& p = j["planners"][name];
    const auto& wall = j["wall_time"]["planners"][name];
    for (const char* key : {"success_rate", "path_length_median", "min_clearance_m_median"})
      EXPECT_TRUE(p.contains(key)) << name << " " << key;
    for (const char* key : {"time_s_median", "time_s_p95", "success_at_s"}) EXPECT_TRUE(wall.contains(key)) << name << " " << key;
    EXPECT_EQ(p["runs"].get<int>(), 5) << name;
    EXPECT_GE(p["success_rate"].get<double>(), 0.0);
    EXPECT_LE(p["success_rate"].get<double>(), 1.0);
    EXPECT_LE(wall["time_s_median"].get<double>(), wall["time_s_p95"].get<double>());
    // Success can only grow with the budget, and never beyond the success rate.
    const double at_quarter = wall["success_at_s"]["0.25"].get<double>(), at_half = wall["success_at_s"]["0.5"].get<double>();
    EXPECT_LE(at_quarter, at_half) << name;
    EXPECT_LE(at_half, p["success_rate"].get<double>()) << name;
  }
  EXPECT_DOUBLE_EQ(j["budget_s"].get<double>(), 0.5);
  EXPECT_TRUE(fs::exists(dir / "success_rates.png"));
  EXPECT_TRUE(fs::exists(dir / "success_vs_budget.png"));
  // Five runs a planner, one line each, as OMPL's benchmark log lays them out.
  std::ifstream log(dir / "ompl_benchmark.log");
  std::string first;
  std::getline(log, first);
  EXPECT_EQ(first, "OMPL version 1.5.2");
  const std::string all = Slurp(dir / "ompl_benchmark.log");
  EXPECT_NE(all.find("2 planners\ngeometric_STOMP\n0 common properties\n8 properties for each run\n"), std::string::npos);
  EXPECT_NE(all.find("5 runs\n"), std::string::npos);
  std::ifstream runs(dir / "runs.jsonl");
  size_t lines = 0;
  for (std::string l; std::getline(runs, l);) ++lines;
  EXPECT_EQ(lines, 10u);
}

}  // namespace
