// Summary statistics of a sample, as every benchmark table prints them.
#pragma once

#include <cstddef>
#include <vector>

namespace restock {

/// Order statistics and mean of a sample; all zero for an empty one.
struct Summary {
  size_t count = 0;
  double min = 0, median = 0, mean = 0, p95 = 0, max = 0;
};

/// Summarizes `values` (NaNs are a caller's bug and are rejected by a thrown RestockError).
/// Percentiles interpolate linearly between order statistics.
Summary Summarize(std::vector<double> values);

}  // namespace restock
