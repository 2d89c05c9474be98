#include "core/common/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/expected.h"

namespace restock {
namespace {

// Order statistics of 1..20 in any order: the median between 10 and 11, the 95th percentile
// interpolated between the 19th and 20th values (at rank 0.95 * 19 = 18.05).
TEST(StatisticsTest, OrderStatisticsInterpolate) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  const Summary s = Summarize(v);
  EXPECT_EQ(s.count, 20u);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 20);
  EXPECT_DOUBLE_EQ(s.median, 10.5);
  EXPECT_DOUBLE_EQ(s.mean, 10.5);
  EXPECT_NEAR(s.p95, 19.05, 1e-12);
}

TEST(StatisticsTest, EmptyIsZeroAndNanIsRefused) {
  const Summary s = Summarize({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.median, 0);
  EXPECT_THROW(Summarize({1.0, std::nan("")}), RestockError);
}

}  // namespace
}  // namespace restock
