// `restock batch run --slurm` against a real Slurm: a one-node cluster on localhost
// (tests/slurm/one_node_cluster.sh), an array job of three tasks, the shards merged and checked
// against the same batch run locally; resume and no duplicates across shards. Skipped, with the
// reason, where the daemons cannot start.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/build_paths.h"
#include "tests/cli/run_restock.h"

namespace restock::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCluster = restock::testing::SourceDir() + "/tests/slurm/one_node_cluster.sh";

// job id -> its exported trial.
std::map<std::string, json> Trials(const fs::path& dir, const fs::path& log) {
  const fs::path file = log.string() + ".jsonl";
  EXPECT_EQ(RunRestock("batch export " + dir.string() + " --jsonl --output " + file.string(), log), 0) << Slurp(log);
  std::map<std::string, json> m;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const json r = json::parse(line);
    EXPECT_FALSE(m.count(r["job_id"])) << "job " << r["job_id"] << " twice";
    m[r["job_id"].get<std::string>()] = r;
  }
  return m;
}

class SlurmBatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshTempDir("restock_slurm");
    fs::create_directories(root_);
    const int rc = WEXITSTATUS(std::system((kCluster + " start " + (root_ / "cluster").string() + " > " +
                                            (root_ / "cluster.out").string() + " 2> " + (root_ / "cluster.err").string())
                                               .c_str()));
    if (rc == 77) GTEST_SKIP() << "no Slurm cluster could be started here: " << Slurp(root_ / "cluster.err");
    ASSERT_EQ(rc, 0) << Slurp(root_ / "cluster.err");
    started_ = true;
    setenv("SLURM_CONF", (root_ / "cluster" / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    if (started_) std::system((kCluster + " stop " + (root_ / "cluster").string()).c_str());
    unsetenv("SLURM_CONF");
  }
  fs::path root_;
  bool started_ = false;
};

TEST_F(SlurmBatchTest, AnArrayJobGivesTheLocalResultsAndResumesWithoutDuplicates) {
  const std::string jobs = "--verb probe --seeds 1:12 --option success-rate=0.5 --option sleep-s=0.2";
  const fs::path slurm = root_ / "slurm_batch", local = root_ / "local_batch";
  ASSERT_EQ(RunRestock("batch run " + jobs + " --slurm --array-size 3 --wait --out " + slurm.string(), root_ / "s.log"), 0)
      << Slurp(root_ / "s.log");
  EXPECT_NE(Slurp(root_ / "s.log").find("12 new jobs from 3 shards"), std::string::npos) << Slurp(root_ / "s.log");
  ASSERT_EQ(RunRestock("batch run " + jobs + " --workers 2 --out " + local.string(), root_ / "l.log"), 0);
  const auto from_slurm = Trials(slurm, root_ / "e1.log"), from_local = Trials(local, root_ / "e2.log");
  ASSERT_EQ(from_slurm.size(), 12u);
  ASSERT_EQ(from_local.size(), 12u);
  for (const auto& [id, r] : from_local) {
    ASSERT_TRUE(from_slurm.count(id)) << id;
    const json& s = from_slurm.at(id);
    EXPECT_EQ(s["success"], r["success"]) << id;
    EXPECT_EQ(s["cause"], r["cause"]) << id;
    EXPECT_EQ(s["status"], "done") << id;
    const int shard = s["shard"].get<int>();
    EXPECT_EQ(shard, static_cast<int>(std::stoi(id.substr(0, 5)) % 3)) << id;  // place I modulo K
    EXPECT_EQ(s["out_dir"], "shards/" + std::to_string(shard) + "/jobs/" + id);
  }

  // A lost task: shard 1's store is gone. Resubmitted, only its four jobs run again; the merge
  // keeps the results merged first and adds nothing twice.
  fs::remove_all(slurm / "shards" / "1");
  ASSERT_EQ(RunRestock("batch run --slurm --array-size 3 --wait --out " + slurm.string(), root_ / "r.log"), 0)
      << Slurp(root_ / "r.log");
  EXPECT_NE(Slurp(root_ / "r.log").find("0 new jobs from 3 shards (12 merged before)"), std::string::npos)
      << Slurp(root_ / "r.log");
  EXPECT_NE(Slurp(slurm / "slurm" / "task-0.log").find("4 finished before, 0 to run"), std::string::npos);
  EXPECT_NE(Slurp(slurm / "slurm" / "task-1.log").find("0 finished before, 4 to run"), std::string::npos);
  const auto again = Trials(slurm, root_ / "e3.log");
  ASSERT_EQ(again.size(), 12u);
  for (const auto& [id, r] : from_slurm) EXPECT_EQ(again.at(id)["finished_at"], r["finished_at"]) << id;
  // The shards are fixed by the array size.
  EXPECT_NE(RunRestock("batch run --slurm --array-size 4 --out " + slurm.string(), root_ / "k.log"), 0);
  EXPECT_NE(Slurp(root_ / "k.log").find("--array-size 3"), std::string::npos) << Slurp(root_ / "k.log");
}

}  // namespace
}  // namespace restock::testing
