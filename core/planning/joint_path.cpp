#include "core/planning/joint_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace restock {

double MinClearanceAlong(const std::vector<VecX>& path, const std::function<double(const VecX&)>& clearance,
                         double step_rad) {
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < path.size(); ++k) {
    if (k == 0) {
      lowest = std::min(lowest, clearance(path[0]));
      continue;
    }
    const double span = (path[k] - path[k - 1]).cwiseAbs().maxCoeff();
    const int steps = std::max(1, static_cast<int>(std::ceil(span / step_rad)));
    for (int s = 1; s <= steps; ++s) lowest = std::min(lowest, clearance(path[k - 1] + (path[k] - path[k - 1]) * (double(s) / steps)));
  }
  return lowest;
}

double JointPathLength(const std::vector<VecX>& path) {
  double length = 0;
  for (size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

}  // namespace restock
