#include "batch/comparison_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/common/expected.h"

namespace restock {
namespace {

// Newcombe (1998a), "Two-sided confidence intervals for the single proportion", Table I,
// method 3 (score interval without continuity correction), printed to four decimals.
TEST(ComparisonStatisticsTest, WilsonIntervalsMatchNewcombesTable) {
  struct Case { int s, n; double lo, hi; };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = WilsonInterval(c.s, c.n);
    EXPECT_NEAR(w.lo, c.lo, 5e-5) << c.s << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, 5e-5) << c.s << "/" << c.n;
  }
  // n of n: the upper bound is exactly 1, the lower one n / (n + z^2).
  const Interval all = WilsonInterval(29, 29);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 29 / (29 + kZ95 * kZ95), 1e-12);
  EXPECT_THROW(WilsonInterval(3, 2), RestockError);
}

// Newcombe (1998b), "Interval estimation for the difference between independent proportions",
// Table II, method 10 (hybrid score, no continuity correction).
TEST(ComparisonStatisticsTest, NewcombeDifferenceMatchesNewcombesTable) {
  struct Case { int s1, n1, s2, n2; double lo, hi; };
  for (const Case& c : {Case{56, 70, 48, 80, 0.0524, 0.3339}, Case{9, 10, 3, 10, 0.1705, 0.8090},
                        Case{5, 56, 0, 29, -0.0381, 0.1926}, Case{0, 10, 0, 20, -0.1611, 0.2775},
                        Case{10, 10, 0, 20, 0.6791, 1.0000}}) {
    const Interval d = NewcombeDifference(c.s1, c.n1, c.s2, c.n2);
    EXPECT_NEAR(d.lo, c.lo, 5e-5) << c.s1 << "/" << c.n1 << " - " << c.s2 << "/" << c.n2;
    EXPECT_NEAR(d.hi, c.hi, 5e-5) << c.s1 << "/" << c.n1 << " - " << c.s2 << "/" << c.n2;
  }
}

// Fisher's lady tasting tea (The Design of Experiments, 1935): 3 of the 4 milk-first cups named
// right. The one-sided p is (C(4,3) C(4,1) + C(4,4) C(4,0)) / C(8,4) = 17/70.
TEST(ComparisonStatisticsTest, FisherExactTestOnTheTeaTasting) {
  EXPECT_NEAR(FisherOneSided(3, 4, 1, 4, /*lower=*/false), 17.0 / 70.0, 1e-12);
  // The other tail holds every table but the one with no right cup: 1 - C(4,0) C(4,4) / 70.
  EXPECT_NEAR(FisherOneSided(3, 4, 1, 4, /*lower=*/true), 69.0 / 70.0, 1e-12);
}

// The dieting example of Fisher's exact test (Wikipedia, after Agresti): 1 of 12 men and 9 of 12
// women dieting. P(S <= 1) = (C(10,0) C(14,12) + C(10,1) C(14,11)) / C(24,12) = 3731 / 2704156.
TEST(ComparisonStatisticsTest, FisherExactTestOnTheDietingTable) {
  EXPECT_NEAR(FisherOneSided(1, 12, 9, 12, /*lower=*/true), 3731.0 / 2704156.0, 1e-12);
  // Equal rates give no evidence either way: both tails hold the observed table.
  EXPECT_GT(FisherOneSided(10, 20, 10, 20, true), 0.5);
  EXPECT_GT(FisherOneSided(10, 20, 10, 20, false), 0.5);
  EXPECT_THROW(FisherOneSided(5, 4, 1, 4, true), RestockError);
}

// Holm (1979): sorted p-values times m, m-1, ..., made monotone; the order of the input kept.
TEST(ComparisonStatisticsTest, HolmStepDown) {
  const std::vector<double> adjusted = HolmAdjusted({0.04, 0.01, 0.03, 0.5});
  EXPECT_NEAR(adjusted[1], 0.04, 1e-12);  // 4 x 0.01
  EXPECT_NEAR(adjusted[2], 0.09, 1e-12);  // 3 x 0.03
  EXPECT_NEAR(adjusted[0], 0.09, 1e-12);  // 2 x 0.04 = 0.08, raised to the previous 0.09
  EXPECT_NEAR(adjusted[3], 0.5, 1e-12);
}

// The exact U tail against brute force: every way of splitting the pooled ranks 1..n1+n2.
TEST(ComparisonStatisticsTest, ExactRankTestAgreesWithEnumeration) {
  const std::vector<double> x = {3.1, 4.2, 5.3, 6.4, 7.5}, y = {1.0, 2.0, 3.5, 4.0};
  const RankTest t = MannWhitneyGreater(x, y);
  ASSERT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.u, 18);  // pairs with x > y: 3.1 beats two, the others all four
  int at_least = 0, total = 0;
  std::function<void(int, int, int)> split = [&](int next, int taken, int rank_sum) {
    if (taken == 5) {
      ++total;
      at_least += rank_sum - 15 >= t.u;
      return;
    }
    for (int r = next; r <= 9; ++r) split(r + 1, taken + 1, rank_sum + r);
  };
  split(1, 0, 0);
  EXPECT_EQ(total, 126);  // C(9, 5)
  EXPECT_NEAR(t.p, static_cast<double>(at_least) / total, 1e-12);
  // Complete separation of 3 against 3: one arrangement in C(6,3) = 20.
  EXPECT_NEAR(MannWhitneyGreater({4, 5, 6}, {1, 2, 3}).p, 0.05, 1e-12);
}

// With ties, the normal approximation: x = {2, 2, 3}, y = {1, 2}. Mean ranks 1, 3, 3, 3, 5 give
// U = 11 - 6 = 5; mean n1 n2 / 2 = 3; variance 6/12 (6 - (27 - 3)/20) = 2.4; with the continuity
// correction z = 1.5 / sqrt(2.4) and p = 0.166461 (the normal's upper tail).
TEST(ComparisonStatisticsTest, TiedRankTestUsesTheCorrectedNormalApproximation) {
  const RankTest t = MannWhitneyGreater({2, 2, 3}, {1, 2});
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.u, 5);
  EXPECT_NEAR(t.p, 0.166461, 1e-6);
  EXPECT_THROW(MannWhitneyGreater({1, NAN}, {2}), RestockError);
}

}  // namespace
}  // namespace restock
