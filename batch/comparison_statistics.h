// The statistics `restock regress` and `restock report` stand on, each pinned against textbook
// values in tests/batch/comparison_statistics_test.cpp: Wilson intervals for a success rate,
// Newcombe's interval for the difference of two rates, Fisher's exact test on a 2 x 2 table,
// Holm's step-down adjustment over many groups, and the Mann-Whitney rank test for times.
#pragma once

#include <vector>

namespace restock {

/// A two-sided confidence interval [lo, hi].
struct Interval {
  double lo = 0, hi = 0;
};

/// The normal quantile of a two-sided 95% interval.
constexpr double kZ95 = 1.959963984540054;

/// Wilson's score interval for `successes` of `trials` (Wilson 1927; Newcombe 1998a, method 3).
/// Unlike the Wald interval it stays inside [0, 1] and keeps its coverage at 0 or n successes.
/// Precondition: 0 <= successes <= trials (trials = 0 gives [0, 1]).
Interval WilsonInterval(int successes, int trials, double z = kZ95);

/// Newcombe's hybrid score interval (Newcombe 1998b, method 10) for p1 - p2, the difference of
/// two independent rates s1/n1 and s2/n2, built from each rate's Wilson interval.
Interval NewcombeDifference(int s1, int n1, int s2, int n2, double z = kZ95);

/// One-sided Fisher exact test on the 2 x 2 table of successes and failures of a new sample
/// (s_new of n_new) against a baseline (s_base of n_base), the margins held fixed. `lower` gives
/// P(S <= s_new), the evidence that the new rate is lower (a regression); otherwise P(S >= s_new).
double FisherOneSided(int s_new, int n_new, int s_base, int n_base, bool lower);

/// Holm's step-down adjustment of p-values for testing them all at once (Holm 1979): the
/// family-wise error stays at alpha however many groups are compared. Same order as the input.
std::vector<double> HolmAdjusted(const std::vector<double>& p);

/// The Mann-Whitney U test of whether `x` tends to be larger than `y` (one-sided). Exact for
/// samples without ties whose sizes multiply to at most 10^4 (the U distribution by counting);
/// otherwise the normal approximation with the tie and continuity corrections.
struct RankTest {
  double u = 0;       // U of x: the pairs (x_i, y_j) with x_i > y_j, ties counting 1/2
  double p = 1;       // P(U >= u) under equal distributions
  bool exact = false;
};
RankTest MannWhitneyGreater(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace restock
