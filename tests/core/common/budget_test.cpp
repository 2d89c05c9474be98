#include "core/common/budget.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace restock {
namespace {

// Copies share one count: what one stage spends, every other holder sees.
TEST(BudgetTest, CopiesShareOneCountAndTheLimitIsExact) {
  const Budget b = Budget::Queries(3);
  const Budget copy = b;
  EXPECT_TRUE(b.limited());
  EXPECT_FALSE(b.timed());
  EXPECT_TRUE(copy.TrySpend());
  EXPECT_TRUE(b.TrySpend());
  EXPECT_FALSE(b.Exhausted());
  EXPECT_EQ(copy.QueriesLeft(), 1);
  EXPECT_TRUE(copy.TrySpend());
  EXPECT_TRUE(b.Exhausted());
  EXPECT_FALSE(b.TrySpend()) << "no query past the limit";
  EXPECT_EQ(b.spent(), 3);
  EXPECT_EQ(b.Describe(), "3 collision queries");
}

// Threads racing for the last queries claim exactly the limit between them.
TEST(BudgetTest, RacingThreadsClaimExactlyTheLimit) {
  constexpr int64_t kLimit = 10000;
  const Budget b = Budget::Queries(kLimit);
  std::vector<std::thread> threads;
  std::vector<int64_t> claimed(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      while (b.TrySpend()) ++claimed[t];
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(claimed[0] + claimed[1] + claimed[2] + claimed[3], kLimit);
  EXPECT_EQ(b.spent(), kLimit);
}

// A default-made budget never runs out, but still counts; a passed wall time refuses every query.
TEST(BudgetTest, UnlimitedCountsAndAPassedTimeRefuses) {
  const Budget none;
  EXPECT_FALSE(none.limited());
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(none.TrySpend());
  none.Spend(10);
  EXPECT_EQ(none.spent(), 15);
  EXPECT_FALSE(none.Exhausted());
  EXPECT_EQ(none.Describe(), "no limit");
  const Budget passed = Budget::WallTime(1e-9);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(passed.timed());
  EXPECT_TRUE(passed.Exhausted());
  EXPECT_FALSE(passed.TrySpend());
  EXPECT_EQ(passed.SecondsLeft(), 0.0);
  EXPECT_EQ(Budget::WallTime(2.5).Describe(), "2.5 s wall time");
}

// A spec is checked once, naming the option; its kind is what results record.
TEST(BudgetTest, SpecsAreCheckedAndNamed) {
  EXPECT_EQ(BudgetSpec({40000, 0}).Problem("planner"), "");
  EXPECT_EQ(BudgetSpec({40000, 0}).Kind(), "collision_queries");
  EXPECT_EQ(BudgetSpec({0, 5}).Kind(), "wall_time");
  EXPECT_EQ(BudgetSpec({10, 5}).Kind(), "collision_queries+wall_time");
  EXPECT_EQ(BudgetSpec({10, 5}).Start().Describe(), "10 collision queries or 5 s wall time");
  EXPECT_NE(BudgetSpec({0, 0}).Problem("--planning").find("--planning: give a number"), std::string::npos);
  EXPECT_NE(BudgetSpec({-1, 0}).Problem("x").find("-1"), std::string::npos);
  EXPECT_NE(BudgetSpec({0, -2}).Problem("x").find("finite number >= 0"), std::string::npos);
}

}  // namespace
}  // namespace restock
