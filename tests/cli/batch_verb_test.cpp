// `restock batch` end to end: crash isolation, resume after kill -9, the same outcomes whatever
// the number of workers, status and export.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "tests/build_paths.h"
#include "tests/cli/run_restock.h"

namespace restock::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The store's trials as `restock batch export --jsonl` writes them.
std::vector<json> Exported(const fs::path& dir) {
  const fs::path file = dir.parent_path() / (dir.filename().string() + ".jsonl");
  EXPECT_EQ(RunRestock("batch export " + dir.string() + " --jsonl --output " + file.string(), dir.string() + ".log"), 0)
      << Slurp(dir.string() + ".log");
  std::vector<json> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
  return rows;
}

std::map<std::string, json> ByJob(const std::vector<json>& rows) {
  std::map<std::string, json> m;
  for (const json& r : rows) m[r.at("job_id").get<std::string>()] = r;
  return m;
}

// A fresh, existing folder for a test's batches and logs.
fs::path TestRoot(const std::string& name) {
  const fs::path root = FreshTempDir(name);
  fs::create_directories(root);
  return root;
}

fs::path WriteJobs(const fs::path& dir, const std::string& yaml) {
  fs::create_directories(dir);
  const fs::path f = dir / "jobs.yaml";
  std::ofstream(f) << yaml;
  return f;
}

// Each way a job can die is recorded with its signal or exit code and the batch goes on: the
// job after them all still runs and succeeds.
TEST(BatchVerbTest, CrashesTimeoutsAndErrorsAreRecordedAndTheBatchGoesOn) {
  const fs::path root = TestRoot("restock_batch_crash");
  const fs::path jobs = WriteJobs(root, R"(jobs:
  - {verb: probe, seed: 1, options: {behaviour: segv}}
  - {verb: probe, seed: 2, options: {behaviour: abort}}
  - {verb: probe, seed: 3, options: {behaviour: hang}}
  - {verb: probe, seed: 4, options: {behaviour: error}}
  - {verb: probe, seed: 5, options: {behaviour: oom, memory-mb: 2048}}
  - {verb: probe, seed: 6}
)");
  const fs::path out = root / "batch";
  ASSERT_EQ(RunRestock("batch run --jobs-file " + jobs.string() + " --workers 3 --timeout-s 3 --memory-limit-mb 512 --out " +
                           out.string(), root / "run.log"), 0)
      << Slurp(root / "run.log");
  const auto rows = ByJob(Exported(out));
  ASSERT_EQ(rows.size(), 6u);
  const json& segv = rows.at("00000-probe-s1");
  EXPECT_EQ(segv["status"], "crashed");
  EXPECT_EQ(segv["signal"], SIGSEGV);
  EXPECT_EQ(rows.at("00001-probe-s2")["signal"], SIGABRT);
  EXPECT_EQ(rows.at("00002-probe-s3")["status"], "timeout");
  EXPECT_EQ(rows.at("00002-probe-s3")["signal"], SIGKILL);
  const json& error = rows.at("00003-probe-s4");
  EXPECT_EQ(error["status"], "error");
  EXPECT_EQ(error["exit_code"], 2);
  EXPECT_NE(error["stderr_tail"].get<std::string>().find("failing on request"), std::string::npos);
  // Over the 512 MB address-space limit the allocation fails inside the job: it aborts alone.
  EXPECT_EQ(rows.at("00004-probe-s5")["status"], "crashed");
  EXPECT_EQ(rows.at("00004-probe-s5")["signal"], SIGABRT);
  for (const auto& [id, r] : rows)
    if (id != "00005-probe-s6") {
      EXPECT_FALSE(r["success"].get<bool>()) << id;
      EXPECT_EQ(r["cause"], r["status"]) << id;
    }
  EXPECT_EQ(rows.at("00005-probe-s6")["status"], "done");
  EXPECT_TRUE(rows.at("00005-probe-s6")["success"].get<bool>());
  EXPECT_LT(rows.at("00002-probe-s3")["job_wall_s"].get<double>(), 3 + 1.0);  // killed at the limit
}

// Starts `restock ARGS` in the background; returns its pid.
pid_t Spawn(const std::string& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec " + restock::testing::RestockBinary() + " " + args + " > " + log.string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// The probe's log: how many times each seed's job started.
std::map<uint64_t, int> Starts(const fs::path& log) {
  std::map<uint64_t, int> starts;
  std::ifstream in(log);
  std::string word;
  uint64_t seed;
  int pid;
  while (in >> word >> seed >> pid) ++starts[seed];
  return starts;
}

// kill -9 of the whole batch three times, at different moments, then a resume to the end: every
// job finished before a kill keeps its row unchanged and never runs again; no job has two rows.
TEST(BatchVerbTest, KillNineAtAnyMomentLosesNoFinishedResultAndRunsNoJobTwice) {
  const fs::path root = TestRoot("restock_batch_kill");
  const fs::path out = root / "batch", probe_log = root / "starts.log";
  setenv("RESTOCK_PROBE_LOG", probe_log.c_str(), 1);
  const std::string args = "batch run --verb probe --seeds 1:24 --option sleep-s=0.3 --option success-rate=0.5 "
                           "--workers 3 --out " + out.string();
  std::map<std::string, json> before;
  for (size_t kill_after : {3u, 9u, 16u}) {
    const pid_t batch = Spawn(args, root / "batch.log");
    // Kill once the store holds at least kill_after jobs (the moment varies with the machine).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
      if (fs::exists(out / "store.sqlite") && Exported(out).size() >= kill_after) break;
    }
    kill(batch, SIGKILL);
    waitpid(batch, nullptr, 0);
    const auto rows = ByJob(Exported(out));
    ASSERT_GE(rows.size(), kill_after);
    ASSERT_LT(rows.size(), 24u) << "the batch ended before it could be killed";
    for (const auto& [id, r] : before) {
      ASSERT_TRUE(rows.count(id)) << id << " was lost";
      EXPECT_EQ(rows.at(id)["finished_at"], r["finished_at"]) << id << " was run again";
    }
    before = rows;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // orphans would write now
  const auto starts_before_resume = Starts(probe_log);
  ASSERT_EQ(RunRestock(args, root / "resume.log"), 0) << Slurp(root / "resume.log");
  unsetenv("RESTOCK_PROBE_LOG");
  const std::vector<json> all = Exported(out);
  const auto rows = ByJob(all);
  EXPECT_EQ(all.size(), 24u);  // one row per job, none twice
  EXPECT_EQ(rows.size(), 24u);
  for (const auto& [id, r] : before) EXPECT_EQ(rows.at(id)["finished_at"], r["finished_at"]) << id;
  const auto starts = Starts(probe_log);
  for (const auto& [id, r] : before) {
    const uint64_t seed = r["seed"].get<uint64_t>();
    // Finished before the last kill: its start count did not grow on resume.
    EXPECT_EQ(starts.at(seed), starts_before_resume.at(seed)) << id << " ran again after it was recorded";
  }
  for (const auto& [id, r] : rows) EXPECT_EQ(r["status"], "done") << id;
  EXPECT_NE(Slurp(root / "resume.log").find("finished before"), std::string::npos);
}

// The outcome of each seed does not depend on how many jobs run at once.
TEST(BatchVerbTest, TheSameSeedsGiveTheSameOutcomesWhateverTheWorkers) {
  const fs::path root = TestRoot("restock_batch_workers");
  std::map<int, std::map<uint64_t, bool>> by_workers;
  for (int workers : {1, 4}) {
    const fs::path out = root / ("w" + std::to_string(workers));
    ASSERT_EQ(RunRestock("batch run --verb probe --seeds 100:119 --option success-rate=0.5 --workers " +
                             std::to_string(workers) + " --out " + out.string(), root / "log"), 0);
    for (const json& r : Exported(out)) by_workers[workers][r["seed"].get<uint64_t>()] = r["success"].get<bool>();
  }
  ASSERT_EQ(by_workers[1].size(), 20u);
  EXPECT_EQ(by_workers[1], by_workers[4]);
  int successes = 0;
  for (const auto& [seed, s] : by_workers[1]) successes += s;
  EXPECT_GT(successes, 0);   // the seeds really decide: neither all nor none succeed
  EXPECT_LT(successes, 20);
}

// A real verb through the batch: recognize on the default scene, one seed, one and two workers.
TEST(BatchVerbTest, RecognizeJobsAreJudgedAgainstGroundTruthWhateverTheWorkers) {
  const fs::path root = TestRoot("restock_batch_recognize");
  std::map<int, std::vector<json>> by_workers;
  for (int workers : {1, 2}) {
    const fs::path out = root / ("w" + std::to_string(workers));
    ASSERT_EQ(RunRestock("batch run --verb recognize --scenario " + restock::testing::SourceDir() +
                             "/scenes/default.yaml --seeds 7:7 --targets E,G --option method=fast --workers " +
                             std::to_string(workers) + " --out " + out.string(), root / "log"), 0)
        << Slurp(root / "log");
    by_workers[workers] = Exported(out);
  }
  ASSERT_EQ(by_workers[1].size(), 2u);
  ASSERT_EQ(by_workers[2].size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const json& a = by_workers[1][i];
    const json& b = by_workers[2][i];
    EXPECT_EQ(a["status"], "done") << a.dump();
    EXPECT_EQ(a["target"], i % 2 ? "G" : "E");
    EXPECT_EQ(a["method"], "fast");
    EXPECT_EQ(a["success"], b["success"]);
    EXPECT_EQ(a["metrics"]["fitness"], b["metrics"]["fitness"]);  // bit for bit
    if (a["target"] == "E" && a["success"].get<bool>()) {
      // E sits on the default tray: judged, its pose error is reported.
      EXPECT_TRUE(a["metrics"].contains("pose_error_mm"));
    }
    if (a["target"] == "G") {
      // G is in the catalog but not on the tray: success is finding nothing, a find is a false positive.
      EXPECT_EQ(a["cause"], a["success"].get<bool>() ? "" : "false_positive") << a.dump();
      EXPECT_FALSE(a["metrics"].contains("pose_error_mm"));
    }
  }
}

// status counts per group with intervals; a folder of another batch refuses new jobs; export CSV.
TEST(BatchVerbTest, StatusExportAndAMismatchedResume) {
  const fs::path root = TestRoot("restock_batch_status");
  const fs::path out = root / "b";
  ASSERT_EQ(RunRestock("batch run --verb probe --seeds 1:10 --option success-rate=0.5 --out " + out.string(),
                       root / "run.log"), 0);
  ASSERT_EQ(RunRestock("batch status " + out.string(), root / "status.log"), 0);
  const std::string status = Slurp(root / "status.log");
  EXPECT_NE(status.find("10 of 10 jobs finished, 10 done"), std::string::npos) << status;
  EXPECT_NE(status.find("probe probe"), std::string::npos) << status;
  EXPECT_NE(RunRestock("batch run --verb probe --seeds 1:11 --out " + out.string(), root / "mismatch.log"), 0);
  EXPECT_NE(Slurp(root / "mismatch.log").find("holds another batch"), std::string::npos);
  ASSERT_EQ(RunRestock("batch export " + out.string() + " --csv --output " + (root / "t.csv").string(), root / "e.log"), 0);
  std::ifstream csv(root / "t.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("job_id"), std::string::npos);
  EXPECT_NE(header.find("success"), std::string::npos);
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 10);
  EXPECT_NE(RunRestock("batch status " + (root / "nothing").string(), root / "none.log"), 0);
  EXPECT_NE(Slurp(root / "none.log").find("no batch store"), std::string::npos);
}

}  // namespace
}  // namespace restock::testing

namespace restock::testing {
namespace {

// regress against a baseline written by --update: the same batch passes, a worse one fails with 1.
TEST(RegressVerbTest, AWorseBatchFailsAndTheSameOnePasses) {
  const fs::path root = TestRoot("restock_regress");
  const fs::path good = root / "good", bad = root / "bad", baseline = root / "baseline.json";
  ASSERT_EQ(RunRestock("batch run --verb probe --seeds 1:40 --option success-rate=0.9 --workers 4 --out " + good.string(),
                       root / "g.log"), 0);
  ASSERT_EQ(RunRestock("batch run --verb probe --seeds 1:40 --option success-rate=0.3 --workers 4 --out " + bad.string(),
                       root / "b.log"), 0);
  ASSERT_EQ(RunRestock("regress --update --baseline " + baseline.string() + " " + good.string(), root / "u.log"), 0)
      << Slurp(root / "u.log");
  const json b = json::parse(Slurp(baseline));
  EXPECT_NE(b["command"].get<std::string>().find("success-rate=0.9"), std::string::npos);
  EXPECT_EQ(b["groups"][0]["trials"], 40);
  EXPECT_EQ(RunRestock("regress --baseline " + baseline.string() + " " + good.string(), root / "same.log"), 0)
      << Slurp(root / "same.log");
  EXPECT_NE(Slurp(root / "same.log").find("no evidence"), std::string::npos);
  EXPECT_EQ(RunRestock("regress --baseline " + baseline.string() + " " + bad.string(), root / "worse.log"), 1)
      << Slurp(root / "worse.log");
  EXPECT_NE(Slurp(root / "worse.log").find("SIGNIFICANT REGRESSION"), std::string::npos);
}

}  // namespace
}  // namespace restock::testing

namespace restock::testing {
namespace {

// A benchmark's --out holds a store in the batch format: status groups it, regress compares it.
TEST(BenchStoreTest, ABenchmarkWritesTheBatchStoreThatRegressReads) {
  const fs::path root = TestRoot("restock_bench_store");
  const fs::path out = root / "bench", baseline = root / "baseline.json";
  ASSERT_EQ(RunRestock("bench recognition --set 2 --scenes 1 --seed 3 --method fast --json " +
                           (root / "bench.json").string() + " --out " + out.string(), root / "run_bench.log"), 0)
      << Slurp(root / "run_bench.log");
  const std::vector<json> trials = Exported(out);
  ASSERT_FALSE(trials.empty());
  // The store holds the table's trials: the same success rate as the benchmark's own summary, and
  // the same rate of absent targets "found" (set 2's 11 products all on the tray; set 1's 7 asked).
  int successes = 0, present = 0, absent = 0, absent_found = 0;
  for (const json& t : trials) {
    const bool is_absent = t["target"].get<std::string>().find(" (absent)") != std::string::npos;
    absent += is_absent;
    present += !is_absent;
    if (is_absent) absent_found += !t["success"].get<bool>();
    else successes += t["success"].get<bool>();
    if (is_absent && !t["success"].get<bool>()) {
      EXPECT_EQ(t["cause"], "false_positive");
    }
  }
  const json summary = json::parse(Slurp(root / "bench.json"));
  EXPECT_EQ(present, 11);
  EXPECT_EQ(absent, 7);
  EXPECT_EQ(summary["absent_recognitions"], absent);
  EXPECT_DOUBLE_EQ(summary["success_rate"].get<double>(), static_cast<double>(successes) / present);
  EXPECT_DOUBLE_EQ(summary["absent_false_positive_rate"].get<double>(), static_cast<double>(absent_found) / absent);
  for (const json& t : trials) {
    EXPECT_EQ(t["verb"], "bench-recognition");
    EXPECT_EQ(t["method"], "fast");
    EXPECT_EQ(t["seed"], 3);
    EXPECT_EQ(t["success"].get<bool>(), t["cause"] == "") << t.dump();
  }
  // The benchmark still prints its own table.
  EXPECT_NE(Slurp(root / "run_bench.log").find("success"), std::string::npos);
  ASSERT_EQ(RunRestock("regress --update --baseline " + baseline.string() + " " + out.string(), root / "u.log"), 0);
  EXPECT_NE(json::parse(Slurp(baseline))["command"].get<std::string>().find("bench recognition --set 2"),
            std::string::npos);
  EXPECT_EQ(RunRestock("regress --baseline " + baseline.string() + " " + out.string(), root / "r.log"), 0);
  // One benchmark per store.
  EXPECT_NE(RunRestock("bench recognition --set 2 --scenes 1 --seed 3 --method fast --out " + out.string(),
                       root / "again.log"), 0);
  EXPECT_NE(Slurp(root / "again.log").find("holds a store already"), std::string::npos);
}

}  // namespace
}  // namespace restock::testing
