#include "core/planning/path_shortcutting.h"

#include <algorithm>
#include <random>

namespace restock {
namespace {

// Whether the straight segment a-b is valid, its ends included.
bool SegmentValid(const VecX& a, const VecX& b, double step_rad, const StateTest& valid, const Budget& budget) {
  return PathPasses({a, b}, step_rad, valid, budget);
}

// The point at arc length s along the path, and the segment it lies on.
VecX PointAt(const std::vector<VecX>& path, const std::vector<double>& at, double s, size_t* segment) {
  size_t k = std::upper_bound(at.begin(), at.end(), s) - at.begin();
  k = std::clamp<size_t>(k, 1, path.size() - 1);
  *segment = k - 1;
  const double len = at[k] - at[k - 1];
  const double t = len > 0 ? (s - at[k - 1]) / len : 0;
  return path[k - 1] + t * (path[k] - path[k - 1]);
}

// From each kept vertex, straight to the farthest later vertex it reaches validly. Cut short by
// the budget, the path is returned as it was (whole and valid).
std::vector<VecX> ReduceVertices(std::vector<VecX> path, double step_rad, const StateTest& valid,
                                 const Budget& budget) {
  std::vector<VecX> reduced = {path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t reach = i + 1;
    for (size_t j = i + 2; j < path.size() && SegmentValid(path[i], path[j], step_rad, valid, budget); ++j) reach = j;
    if (budget.Exhausted()) return path;
    reduced.push_back(path[reach]);
    i = reach;
  }
  return reduced;
}

}  // namespace

std::vector<VecX> ShortcutPath(std::vector<VecX> path, double step_rad, const StateTest& valid,
                               const ShortcutConfig& config, const Budget& budget) {
  if (path.size() < 3) return path;
  path = ReduceVertices(std::move(path), step_rad, valid, budget);
  // Random shortcuts between two points on different segments.
  std::mt19937_64 rng(config.seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull);
  for (int attempt = 0; attempt < config.random_shortcuts && path.size() >= 3 && !budget.Exhausted(); ++attempt) {
    std::vector<double> at = {0};
    for (size_t k = 1; k < path.size(); ++k) at.push_back(at.back() + (path[k] - path[k - 1]).norm());
    std::uniform_real_distribution<double> along(0, at.back());
    double s1 = along(rng), s2 = along(rng);
    if (s1 > s2) std::swap(s1, s2);
    size_t k1 = 0, k2 = 0;
    const VecX p1 = PointAt(path, at, s1, &k1), p2 = PointAt(path, at, s2, &k2);
    if (k1 == k2) continue;  // on one segment already straight
    if (!SegmentValid(p1, p2, step_rad, valid, budget)) continue;
    std::vector<VecX> shorter(path.begin(), path.begin() + static_cast<long>(k1) + 1);
    if ((p1 - shorter.back()).norm() > 1e-12) shorter.push_back(p1);
    if ((p2 - path[k2 + 1]).norm() > 1e-12) shorter.push_back(p2);
    shorter.insert(shorter.end(), path.begin() + static_cast<long>(k2) + 1, path.end());
    path = std::move(shorter);
  }
  // A shortcut adds its two ends as vertices: join what it left straight where possible.
  return ReduceVertices(std::move(path), step_rad, valid, budget);
}

}  // namespace restock
