#include "batch/comparison_statistics.h"

#include <boost/math/distributions/hypergeometric.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/expected.h"

namespace restock {
namespace {

void CheckCounts(int successes, int trials, const char* what) {
  if (trials < 0 || successes < 0 || successes > trials)
    ThrowInvalid(std::string("statistics: ") + what + " has " + std::to_string(successes) + " successes of " +
                 std::to_string(trials) + " trials");
}

// The standard normal's upper tail.
double UpperTail(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

// P(U >= u) by counting: the U distribution's counts are the coefficients of the Gaussian
// binomial [n1 + n2 choose n1]_q, built as prod_i (1 - q^(n2+i)) / (1 - q^i).
double ExactUpperTail(int n1, int n2, double u) {
  const int degree = n1 * n2;
  std::vector<double> c(degree + 1, 0.0);
  c[0] = 1;
  for (int i = 1; i <= n1; ++i) {
    for (int k = degree; k >= n2 + i; --k) c[k] -= c[k - n2 - i];
    for (int k = i; k <= degree; ++k) c[k] += c[k - i];
  }
  const double total = std::accumulate(c.begin(), c.end(), 0.0);
  double tail = 0;
  for (int k = static_cast<int>(std::ceil(u - 1e-9)); k <= degree; ++k) tail += c[k];
  return std::min(1.0, tail / total);
}

}  // namespace

Interval WilsonInterval(int s, int n, double z) {
  CheckCounts(s, n, "a Wilson interval");
  if (n == 0) return {0, 1};
  const double p = static_cast<double>(s) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  // At 0 or n successes the bound is exactly 0 or 1; rounding must not move it.
  return {s == 0 ? 0.0 : std::max(0.0, centre - half), s == n ? 1.0 : std::min(1.0, centre + half)};
}

Interval NewcombeDifference(int s1, int n1, int s2, int n2, double z) {
  CheckCounts(s1, n1, "the first rate");
  CheckCounts(s2, n2, "the second rate");
  if (n1 == 0 || n2 == 0) return {-1, 1};
  const double p1 = static_cast<double>(s1) / n1, p2 = static_cast<double>(s2) / n2;
  const Interval w1 = WilsonInterval(s1, n1, z), w2 = WilsonInterval(s2, n2, z);
  const double d = p1 - p2;
  return {d - std::sqrt((p1 - w1.lo) * (p1 - w1.lo) + (w2.hi - p2) * (w2.hi - p2)),
          d + std::sqrt((w1.hi - p1) * (w1.hi - p1) + (p2 - w2.lo) * (p2 - w2.lo))};
}

double FisherOneSided(int s_new, int n_new, int s_base, int n_base, bool lower) {
  CheckCounts(s_new, n_new, "the new sample");
  CheckCounts(s_base, n_base, "the baseline");
  // S, the new sample's successes, is hypergeometric: n_new drawn from all trials, which hold
  // every success of both samples (Boost.Math's distribution).
  const unsigned successes = s_new + s_base, n = n_new + n_base;
  if (n_new == 0 || n_base == 0) return 1;
  const boost::math::hypergeometric_distribution<double> S(successes, n_new, n);
  const unsigned lo = successes > static_cast<unsigned>(n_base) ? successes - n_base : 0;
  double p = 1;
  if (lower) p = boost::math::cdf(S, static_cast<unsigned>(s_new));
  else if (static_cast<unsigned>(s_new) > lo) p = boost::math::cdf(boost::math::complement(S, static_cast<unsigned>(s_new - 1)));
  return std::min(1.0, p);
}

std::vector<double> HolmAdjusted(const std::vector<double>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  double running = 0;
  for (size_t r = 0; r < order.size(); ++r) {
    running = std::max(running, std::min(1.0, static_cast<double>(p.size() - r) * p[order[r]]));
    adjusted[order[r]] = running;
  }
  return adjusted;
}

RankTest MannWhitneyGreater(const std::vector<double>& x, const std::vector<double>& y) {
  RankTest t;
  if (x.empty() || y.empty()) return t;
  for (const auto* v : {&x, &y})
    for (double value : *v)
      if (!std::isfinite(value)) ThrowInvalid("statistics: a rank test got " + std::to_string(value));
  // Ranks of the pooled sample, ties sharing their mean rank.
  std::vector<std::pair<double, int>> pooled;
  for (double v : x) pooled.push_back({v, 0});
  for (double v : y) pooled.push_back({v, 1});
  std::sort(pooled.begin(), pooled.end());
  const double n1 = x.size(), n2 = y.size(), n = n1 + n2;
  double rank_sum_x = 0, tie_term = 0;
  for (size_t i = 0; i < pooled.size();) {
    size_t j = i;
    while (j < pooled.size() && pooled[j].first == pooled[i].first) ++j;
    const double mean_rank = (i + 1 + j) / 2.0, tied = static_cast<double>(j - i);
    for (size_t k = i; k < j; ++k)
      if (pooled[k].second == 0) rank_sum_x += mean_rank;
    tie_term += tied * tied * tied - tied;
    i = j;
  }
  t.u = rank_sum_x - n1 * (n1 + 1) / 2;
  if (tie_term == 0 && n1 * n2 <= 1e4) {
    t.exact = true;
    t.p = ExactUpperTail(static_cast<int>(n1), static_cast<int>(n2), t.u);
    return t;
  }
  const double variance = n1 * n2 / 12.0 * ((n + 1) - tie_term / (n * (n - 1)));
  if (variance <= 0) return t;  // every value equal: no evidence either way
  t.p = UpperTail((t.u - n1 * n2 / 2.0 - 0.5) / std::sqrt(variance));
  return t;
}

}  // namespace restock
