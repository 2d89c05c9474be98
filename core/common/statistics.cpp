#include "core/common/statistics.h"

#include <algorithm>
#include <cmath>

#include "core/common/expected.h"

namespace restock {
namespace {

// Linear interpolation between the order statistics of a sorted sample.
double Percentile(const std::vector<double>& sorted, double fraction) {
  const double at = fraction * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

Summary Summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  for (double x : v)
    if (std::isnan(x)) throw RestockError(MakeError(ErrorCode::kInternal, "statistics: a NaN in the sample"));
  std::sort(v.begin(), v.end());
  s.count = v.size();
  s.min = v.front();
  s.max = v.back();
  s.median = Percentile(v, 0.5);
  s.p95 = Percentile(v, 0.95);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

}  // namespace restock
