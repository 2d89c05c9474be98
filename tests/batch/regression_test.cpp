#include "batch/regression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <fstream>

#include "core/common/expected.h"

namespace restock {
namespace {

GroupCounts Counts(const std::string& target, int successes, int trials, double wall_s = 1.0) {
  GroupCounts g;
  g.key = {"run", "default", target, "STOMP", "slipping", "fast"};
  g.successes = successes;
  g.trials = trials;
  g.wall_s.assign(trials, wall_s);
  return g;
}

// 18/20 falling to 9/20 is a regression (one-sided Fisher p ~ 0.003, under 0.05 even doubled by
// Holm for two groups); an unchanged group is not; 5/20 rising to 19/20 is an improvement.
TEST(RegressionTest, VerdictsFollowTheExactTestsAfterHolm) {
  Baseline base;
  base.groups = {Counts("E", 18, 20), Counts("F", 10, 20), Counts("K", 5, 20)};
  const RegressionReport r =
      CompareWithBaseline(base, {Counts("E", 9, 20), Counts("F", 10, 20), Counts("K", 19, 20)});
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].verdict, Verdict::kRegression);
  EXPECT_NEAR(r.rows[0].p_lower, std::min(1.0, 3 * FisherOneSided(9, 20, 18, 20, true)), 1e-12);
  EXPECT_LT(r.rows[0].difference.hi, 0);  // the interval of the difference excludes 0
  EXPECT_EQ(r.rows[1].verdict, Verdict::kNoEvidence);
  EXPECT_EQ(r.rows[2].verdict, Verdict::kImprovement);
  EXPECT_TRUE(r.any_regression);
}

// A one-trial dip is no evidence: 19/20 against 20/20 has p = 0.5.
TEST(RegressionTest, ASmallDipIsNoEvidence) {
  Baseline base;
  base.groups = {Counts("E", 20, 20)};
  const RegressionReport r = CompareWithBaseline(base, {Counts("E", 19, 20)});
  EXPECT_EQ(r.rows[0].verdict, Verdict::kNoEvidence);
  EXPECT_NEAR(r.rows[0].p_lower, 0.5, 1e-12);
  EXPECT_FALSE(r.any_regression);
}

// The smallest drop a group can flag, from the hypergeometric tail by hand: against 20/20, 15/20
// has P = C(20,5)/C(40,5) = 0.0236 < 0.05 and 16/20 has C(20,4)/C(40,4) = 0.053, so 25% is the
// smallest flagged drop; 1/1 against 0/1 has P = 0.5, so one trial each can flag nothing.
TEST(RegressionTest, TheSmallestFlaggedDropFollowsTheSampleSizes) {
  EXPECT_NEAR(SmallestFlaggedDrop(20, 20, 20, 0.05), 0.25, 1e-12);
  EXPECT_TRUE(std::isnan(SmallestFlaggedDrop(1, 1, 1, 0.05)));
  EXPECT_TRUE(std::isnan(SmallestFlaggedDrop(2, 2, 2, 0.05 / 6)));  // CI's old plan groups: 2/2 -> 0/2
  Baseline base;
  base.groups = {Counts("E", 1, 1), Counts("F", 20, 20)};
  const RegressionReport r = CompareWithBaseline(base, {Counts("E", 0, 1), Counts("F", 20, 20)});
  EXPECT_EQ(r.unflaggable, 1);
  EXPECT_TRUE(std::isnan(r.rows[0].smallest_flagged_drop));
  // Holm's first threshold over two groups is 0.025: 15/20 (P 0.0236) is still flagged.
  EXPECT_NEAR(r.rows[1].smallest_flagged_drop, 0.25, 1e-12);
  std::ostringstream printed;
  PrintRegression(r, printed);
  EXPECT_NE(printed.str().find("too few trials to flag any drop"), std::string::npos) << printed.str();
}

TEST(RegressionTest, MissingAndNewGroupsAreReportedNotTested) {
  Baseline base;
  base.groups = {Counts("E", 20, 20)};
  const RegressionReport r = CompareWithBaseline(base, {Counts("F", 0, 20)});
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].verdict, Verdict::kNotInBatch);
  EXPECT_EQ(r.rows[1].verdict, Verdict::kNotInBaseline);
  EXPECT_FALSE(r.any_regression);
}

// Slower trials are flagged by the rank test, not by the success verdict.
TEST(RegressionTest, SlowerTrialsAreFlaggedByTheRankTest) {
  Baseline base;
  base.groups = {Counts("E", 10, 10)};
  for (int i = 0; i < 10; ++i) base.groups[0].wall_s[i] = 1.0 + 0.01 * i;
  GroupCounts slow = Counts("E", 10, 10);
  for (int i = 0; i < 10; ++i) slow.wall_s[i] = 2.0 + 0.01 * i;
  const RegressionReport r = CompareWithBaseline(base, {slow});
  EXPECT_TRUE(r.rows[0].slower);
  EXPECT_NEAR(r.rows[0].p_slower, 1.0 / 184756, 1e-12);  // complete separation: 1 / C(20, 10)
  EXPECT_EQ(r.rows[0].verdict, Verdict::kNoEvidence);
}

TEST(RegressionTest, BaselinesRoundTripAndBadOnesAreNamed) {
  Baseline b;
  b.command = "restock batch run --verb probe --seeds 1:4 --out x";
  b.groups = {Counts("E", 3, 4)};
  b.groups[0].causes["collision"] = 1;
  const auto path = std::filesystem::temp_directory_path() / "restock_baseline.json";
  std::ofstream(path) << BaselineJson(b).dump();
  const Baseline back = LoadBaseline(path.string());
  EXPECT_EQ(back.command, b.command);
  ASSERT_EQ(back.groups.size(), 1u);
  EXPECT_EQ(back.groups[0].key, b.groups[0].key);
  EXPECT_EQ(back.groups[0].successes, 3);
  EXPECT_EQ(back.groups[0].causes.at("collision"), 1);

  nlohmann::json bad = BaselineJson(b);
  bad["groups"][0]["successes"] = 7;
  std::ofstream(path) << bad.dump();
  try {
    LoadBaseline(path.string());
    FAIL();
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("groups[0]"), std::string::npos) << e.what();
  }
  bad = BaselineJson(b);
  bad["groups"][0].erase("trials");
  std::ofstream(path) << bad.dump();
  try {
    LoadBaseline(path.string());
    FAIL();
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("groups[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace restock
