#include "core/planning/joint_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace restock {

int StepsBetween(const VecX& a, const VecX& b, double step_rad) {
  return std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / step_rad)));
}

bool VisitAlong(const std::vector<VecX>& path, double step_rad, const std::function<bool(const VecX&)>& visit) {
  if (path.empty() || !visit(path[0])) return false;
  for (size_t k = 1; k < path.size(); ++k) {
    const VecX& a = path[k - 1];
    const VecX& b = path[k];
    const int steps = StepsBetween(a, b, step_rad);
    for (int s = 1; s <= steps; ++s)
      if (!visit(a + (b - a) * (double(s) / steps))) return false;
  }
  return true;
}

double MinClearanceAlong(const std::vector<VecX>& path, const std::function<double(const VecX&)>& clearance,
                         double step_rad) {
  double lowest = std::numeric_limits<double>::infinity();
  VisitAlong(path, step_rad, [&](const VecX& q) {
    lowest = std::min(lowest, clearance(q));
    return true;
  });
  return lowest;
}

double JointPathLength(const std::vector<VecX>& path) {
  double length = 0;
  for (size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  return length;
}

}  // namespace restock
