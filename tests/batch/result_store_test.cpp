#include "batch/result_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "batch/trial_groups.h"
#include "core/common/expected.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d;
}

JobRow Row(uint64_t seed, bool success, const std::string& target = "E") {
  JobRow r;
  r.job = {"probe", "", seed, {{"target", target}}};
  r.key = JobKey(r.job);
  r.id = JobId(r.job, seed);
  r.ordinal = seed;
  r.status = JobStatus::kDone;
  r.started_at = 1000 + seed;
  r.finished_at = 1001 + seed;
  r.wall_s = 1;
  r.host = "h";
  r.version = "v";
  r.trials.push_back({target, "", "", "", success, success ? "" : "unlucky", 0.5, R"({"x":1.5})"});
  return r;
}

TEST(ResultStoreTest, RowsSurviveReopeningAndComeBackAsWritten) {
  const fs::path dir = FreshDir("restock_store_roundtrip");
  {
    ResultStore s = ResultStore::Open(dir.string(), true);
    s.SetJobs({Row(1, true).job, Row(2, false).job});
    JobRow crashed = Row(2, false);
    crashed.status = JobStatus::kCrashed;
    crashed.signal = 11;
    crashed.stderr_tail = "Segmentation fault, 'quoted'";
    s.Insert(Row(1, true));
    s.Insert(crashed);
  }
  const ResultStore s = ResultStore::Open(dir.string(), false);
  ASSERT_EQ(s.Jobs()->size(), 2u);
  const std::vector<JobRow> rows = s.AllJobs();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].key, Row(1, true).key);
  EXPECT_EQ(rows[1].status, JobStatus::kCrashed);
  EXPECT_EQ(rows[1].signal, 11);
  EXPECT_EQ(rows[1].stderr_tail, "Segmentation fault, 'quoted'");
  ASSERT_EQ(rows[1].trials.size(), 1u);
  EXPECT_FALSE(rows[1].trials[0].success);
  EXPECT_EQ(rows[1].trials[0].metrics, R"({"x":1.5})");
  EXPECT_DOUBLE_EQ(rows[0].started_at, 1001);
}

TEST(ResultStoreTest, AJobIsNeverRecordedTwice) {
  const fs::path dir = FreshDir("restock_store_twice");
  ResultStore s = ResultStore::Open(dir.string(), true);
  s.Insert(Row(1, true));
  EXPECT_THROW(s.Insert(Row(1, false)), RestockError);
  EXPECT_FALSE(s.InsertIfNew(Row(1, false)));
  EXPECT_TRUE(s.InsertIfNew(Row(2, false)));
  EXPECT_EQ(s.JobCount(), 2u);
  EXPECT_TRUE(s.AllJobs()[0].trials[0].success);  // the first record stands
}

// The journal is SQLite's write-ahead log, and a reader sees committed rows while the writer is open.
TEST(ResultStoreTest, TheStoreIsInWalModeAndReadableWhileOpen) {
  const fs::path dir = FreshDir("restock_store_wal");
  ResultStore writer = ResultStore::Open(dir.string(), true);
  writer.Insert(Row(1, true));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(StorePath(dir.string()).c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  EXPECT_EQ(ResultStore::Open(dir.string(), false).JobCount(), 1u);
  writer.Insert(Row(2, true));
  EXPECT_EQ(ResultStore::Open(dir.string(), false).JobCount(), 2u);
}

TEST(ResultStoreTest, AMissingOrForeignStoreIsNamed) {
  const fs::path dir = FreshDir("restock_store_foreign");
  try {
    ResultStore::Open(dir.string(), false);
    FAIL() << "opened a missing store";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos);
  }
  fs::create_directories(dir);
  std::ofstream(StorePath(dir.string())) << "this is not a database, just text long enough to be read as a header";
  try {
    ResultStore::Open(dir.string(), false);
    FAIL() << "opened a text file as a store";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("store.sqlite"), std::string::npos) << e.what();
  }
}

// A real store truncated, or with bytes flipped in its schema: an error naming the store, in
// printable text (SQLite quotes the corrupt schema), never a crash.
TEST(ResultStoreTest, ACorruptStoreIsNamedInPrintableText) {
  const fs::path dir = FreshDir("restock_store_corrupt");
  {
    ResultStore store = ResultStore::Open(dir.string(), true);
    for (int i = 0; i < 200; ++i) store.Insert(Row(i, i % 2 == 0, "E"));
  }
  const std::string path = StorePath(dir.string());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 4096u);
  std::string flipped = bytes;
  for (size_t i = 100; i < 4096; i += 7) flipped[i] = static_cast<char>(~flipped[i]);
  for (const std::string& damaged : {bytes.substr(0, bytes.size() / 2), flipped}) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
    try {
      const ResultStore store = ResultStore::Open(dir.string(), false);
      store.AllJobs();
      FAIL() << "read a damaged store";
    } catch (const RestockError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("store.sqlite"), std::string::npos) << m;
      EXPECT_TRUE(std::all_of(m.begin(), m.end(), [](char c) { return c >= 0x20 && c < 0x7f; })) << m;
    }
  }
}

// Groups count trials by their fields; the scenario by its file's stem.
TEST(ResultStoreTest, TrialsGroupByTargetAndScenario) {
  std::vector<JobRow> rows = {Row(1, true, "E"), Row(2, false, "E"), Row(3, false, "F")};
  rows[0].job.scenario = "/a/b/default.yaml";
  rows[1].job.scenario = "/c/default.yaml";
  rows[2].job.scenario = "/c/default.yaml";
  const std::vector<GroupCounts> groups = GroupTrials(rows);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(GroupLabel(groups[0].key), "probe default E");
  EXPECT_EQ(groups[0].trials, 2);
  EXPECT_EQ(groups[0].successes, 1);
  EXPECT_EQ(groups[0].causes.at("unlucky"), 1);
  EXPECT_EQ(groups[1].key.target, "F");
}

}  // namespace
}  // namespace restock
