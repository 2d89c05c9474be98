// `restock bench task` as a user runs it: in this process, or as a resumable batch of run jobs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/run_restock.h"

namespace restock {
namespace {

using testing::FreshTempDir;
using testing::RunRestock;
using testing::Slurp;

nlohmann::json ReadJson(const std::filesystem::path& p) { return nlohmann::json::parse(Slurp(p)); }

// Two scenes of K with two workers count what the same scenes run in process count (every
// cause's rate), and the same command on the same folder resumes the batch: nothing is run
// again (the store keeps its two jobs, each job's folder its first result) and the table is the
// same. Another batch in that folder is refused without touching what the first wrote.
TEST(TaskBenchTest, WorkersCountWhatTheProcessCountsAndAResumeRunsNothingAgain) {
  const auto dir = FreshTempDir("restock_task_bench_workers");
  std::filesystem::create_directories(dir);
  const std::string scenes = "bench task --scenes 2 --seed 121 --targets K";
  ASSERT_EQ(RunRestock(scenes + " --json " + (dir / "inline.json").string(), dir / "inline.log"), 0)
      << Slurp(dir / "inline.log");
  const std::string batch = scenes + " --workers 2 --out " + (dir / "batch").string();
  ASSERT_EQ(RunRestock(batch + " --json " + (dir / "first.json").string(), dir / "first.log"), 0) << Slurp(dir / "first.log");
  const auto job_results = [&] {
    std::vector<std::string> texts;
    for (const auto& job : std::filesystem::directory_iterator(dir / "batch" / "jobs"))
      texts.push_back(Slurp(job.path() / "result.json"));
    std::sort(texts.begin(), texts.end());
    return texts;
  };
  const std::vector<std::string> before = job_results();
  ASSERT_EQ(before.size(), 2u);
  ASSERT_EQ(RunRestock(batch + " --json " + (dir / "again.json").string(), dir / "again.log"), 0) << Slurp(dir / "again.log");
  EXPECT_NE(Slurp(dir / "again.log").find("2 finished before, 0 to run"), std::string::npos) << Slurp(dir / "again.log");
  EXPECT_EQ(job_results(), before);
  const nlohmann::json inline_run = ReadJson(dir / "inline.json"), first = ReadJson(dir / "first.json"),
                       again = ReadJson(dir / "again.json");
  EXPECT_EQ(first.at("targets").at("K").at("cause_rates"), inline_run.at("targets").at("K").at("cause_rates"));
  EXPECT_EQ(first.at("targets").at("K").at("targets"), 2);
  EXPECT_EQ(again.at("targets"), first.at("targets"));
  EXPECT_EQ(first.at("rejected_draws"), inline_run.at("rejected_draws"));
  EXPECT_TRUE(first.at("failed_jobs").empty());
  // Another batch in the same folder is refused, and the finished one's records stay.
  const std::string records = Slurp(dir / "batch" / "runs.jsonl");
  ASSERT_FALSE(records.empty());
  EXPECT_NE(RunRestock("bench task --scenes 3 --seed 121 --targets K --workers 2 --out " + (dir / "batch").string(),
                       dir / "other.log"), 0);
  EXPECT_NE(Slurp(dir / "other.log").find("holds another batch"), std::string::npos) << Slurp(dir / "other.log");
  EXPECT_EQ(Slurp(dir / "batch" / "runs.jsonl"), records);
}

// --workers needs the folder its batch lives in.
TEST(TaskBenchTest, WorkersWithoutAFolderAreRefusedByName) {
  const auto dir = FreshTempDir("restock_task_bench_no_out");
  std::filesystem::create_directories(dir);
  EXPECT_NE(RunRestock("bench task --scenes 1 --workers 2", dir / "log"), 0);
  EXPECT_NE(Slurp(dir / "log").find("--out"), std::string::npos) << Slurp(dir / "log");
}

}  // namespace
}  // namespace restock
