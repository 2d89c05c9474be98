#include "batch/job.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/common/expected.h"
#include "tests/build_paths.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = restock::testing::SourceDir() + "/scenes/default.yaml";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const RestockError& e) {
    return e.what();
  }
  return "";
}

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

// recognize and plan take one target, so each target is its own job; run takes the list.
TEST(JobTest, ExpandingABatchMakesOneJobPerSeedAndSingleTarget) {
  BatchSpec spec{"recognize", {kScenario}, 3, 5, {"E", "F"}, {{"method", "fast"}}};
  const std::vector<Job> jobs = ExpandBatch(spec);
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[0].options.at("target"), "E");
  EXPECT_EQ(jobs[1].options.at("target"), "F");
  EXPECT_EQ(jobs[5].seed, 5u);
  spec.verb = "run";
  const std::vector<Job> runs = ExpandBatch(spec);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].options.at("targets"), "E,F");
  EXPECT_FALSE(runs[0].options.count("target"));
}

TEST(JobTest, KeysAreUniqueAndStableAndIdsAreSafeFolderNames) {
  Job a{"plan", kScenario, 7, {{"target", "E"}, {"planner", "RRTConnect"}}};
  Job b = a;
  b.options = {{"planner", "RRTConnect"}, {"target", "E"}};  // the same options in another order
  EXPECT_EQ(JobKey(a), JobKey(b));
  b.seed = 8;
  EXPECT_NE(JobKey(a), JobKey(b));
  EXPECT_EQ(JobId(a, 12), "00012-plan-default-s7-E");
  a.options["target"] = "a/b c";
  EXPECT_EQ(JobId(a, 1).find('/'), std::string::npos);
  const std::vector<std::string> args = JobArguments(Job{"run", kScenario, 4, {{"no-reactive", "true"}}}, "/o");
  EXPECT_EQ(args, (std::vector<std::string>{"run", "--scenario", kScenario, "--seed", "4", "--no-reactive", "--out", "/o"}));
}

TEST(JobTest, BadBatchesAreRefusedByName) {
  EXPECT_NE(ErrorOf([] { ExpandBatch({"fly", {kScenario}, 1, 1, {}, {}}); }).find("unknown verb 'fly'"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandBatch({"plan", {kScenario}, 1, 1, {}, {}}); }).find("needs --targets"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandBatch({"run", {kScenario}, 1, 1, {}, {{"planer", "X"}}}); }).find("no option 'planer'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandBatch({"run", {"/no/such.yaml"}, 1, 1, {}, {}}); }).find("/no/such.yaml"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSeedRange("5:2"); }).find("ends before it begins"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSeedRange("1:x"); }).find("'x' is not a seed"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSeedRange("-3"); }).find("is not a seed"), std::string::npos);
  EXPECT_EQ(ParseSeedRange("4"), (std::pair<uint64_t, uint64_t>{4, 4}));
  // The same job twice would run twice: refused.
  EXPECT_NE(ErrorOf([] { ExpandBatch({"recognize", {kScenario}, 1, 1, {"E", "E"}, {}}); }).find("listed twice"),
            std::string::npos);
}

// Resource limits: a typo in a seed range or a jobs file of millions of entries fails before a
// single job is made, naming the range or the field and the limit.
TEST(JobTest, ABatchOfMoreThanTheLimitIsRefusedBeforeAnyJobIsMade) {
  const std::string limit = "more than " + std::to_string(kMaxBatchJobs) + " jobs";
  EXPECT_NE(ErrorOf([] { ExpandBatch({"probe", {""}, 1, 1'000'000'000, {}, {}}); }).find("1:1000000000 makes the batch " + limit),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandBatch({"probe", {""}, 0, UINT64_MAX, {}, {}}); }).find(limit), std::string::npos);
  // One job per target: 60,000 seeds of two targets are 120,000 jobs.
  EXPECT_NE(ErrorOf([] { ExpandBatch({"recognize", {kScenario}, 1, 60'000, {"E", "F"}, {}}); }).find(limit),
            std::string::npos);
  EXPECT_EQ(ExpandBatch({"probe", {""}, 1, kMaxBatchJobs, {}, {}}).size(), kMaxBatchJobs);  // the limit itself is fine
  const fs::path two = WriteFile("jobs_limit.yaml", "jobs:\n  - {verb: probe, seeds: '1:60000'}\n"
                                                    "  - {verb: probe, seeds: '60001:120000'}\n");
  const std::string e = ErrorOf([&] { LoadJobsFile(two.string()); });
  EXPECT_NE(e.find("jobs[1]"), std::string::npos) << e;
  EXPECT_NE(e.find(limit), std::string::npos) << e;
}

// Scenarios are relative to the jobs file; an error names the file and the entry's field.
TEST(JobTest, AJobsFileExpandsEachEntryAndNamesItsErrors) {
  const fs::path dir = fs::path(restock::testing::SourceDir()) / "scenes";
  const fs::path file = dir / "jobs_test_tmp.yaml";
  std::ofstream(file) << "jobs:\n"
                         "  - {verb: run, scenario: default.yaml, seeds: '1:2', targets: [E], options: {planner: RRTConnect}}\n"
                         "  - {verb: probe, seed: 9, options: {success-rate: 0.5}}\n";
  const std::vector<Job> jobs = LoadJobsFile(file.string());
  fs::remove(file);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].scenario, (dir / "default.yaml").string());
  EXPECT_EQ(jobs[1].options.at("planner"), "RRTConnect");
  EXPECT_EQ(jobs[2].verb, "probe");
  EXPECT_EQ(JobsFromJson(JobsToJson(jobs), "here").size(), 3u);
  EXPECT_EQ(JobKey(JobsFromJson(JobsToJson(jobs), "here")[1]), JobKey(jobs[1]));

  const fs::path bad = WriteFile("jobs_bad.yaml", "jobs:\n  - {verb: run, scenario: nowhere.yaml, seed: 1}\n");
  const std::string e = ErrorOf([&] { LoadJobsFile(bad.string()); });
  EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
  EXPECT_NE(e.find("jobs[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("nowhere.yaml"), std::string::npos) << e;
  const fs::path both = WriteFile("jobs_both.yaml", "jobs:\n  - {verb: probe, seed: 1, seeds: '1:3'}\n");
  EXPECT_NE(ErrorOf([&] { LoadJobsFile(both.string()); }).find("either 'seed' or 'seeds'"), std::string::npos);
  const fs::path typo = WriteFile("jobs_typo.yaml", "jobs:\n  - {verb: probe, seed: 1, option: {}}\n");
  EXPECT_NE(ErrorOf([&] { LoadJobsFile(typo.string()); }).find("unknown field"), std::string::npos);
}

}  // namespace
}  // namespace restock
