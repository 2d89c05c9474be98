#include "sim/judge/scoring.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/catalog/product_symmetry.h"

namespace restock {

int ClusterInstance(const Points& cluster_B, const std::vector<ProductTruth>& truths,
                    const std::vector<const ProductSpec*>& specs) {
  constexpr double kMargin = 0.005;
  std::vector<int> votes(truths.size(), 0);
  std::vector<Pose> X_OB(truths.size());
  for (size_t k = 0; k < truths.size(); ++k) X_OB[k] = truths[k].X_BO.inverse();
  for (const auto& p : cluster_B) {
    for (size_t k = 0; k < truths.size(); ++k) {
      const Vec3 q = X_OB[k] * p.cast<double>();
      const Eigen::AlignedBox3d box(specs[k]->bounds.min() - Vec3::Constant(kMargin),
                                    specs[k]->bounds.max() + Vec3::Constant(kMargin));
      if (box.contains(q)) { ++votes[k]; break; }
    }
  }
  const auto best = std::max_element(votes.begin(), votes.end());
  if (best == votes.end() || 2 * *best < static_cast<int>(cluster_B.size())) return -1;
  return static_cast<int>(best - votes.begin());
}

namespace {

double AngleDeg(const Mat3& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

// Yaw of a rotation's x axis in the base xy plane.
double Yaw(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

double WrapDeg(double a, double period) {
  a = std::fmod(std::fabs(a), period);
  return std::min(a, period - a);
}

}  // namespace

PoseError ComputePoseError(const ProductSpec& spec, const Pose& X_true, const Pose& X_est) {
  PoseError e;
  const Vec3 c = spec.bounds.center();
  const Vec3 d = X_est * c - X_true * c;
  e.trans_m = d.norm();
  e.horizontal_m = d.head<2>().norm();
  e.vertical_m = std::fabs(d.z());
  const Mat3 R = X_true.linear().transpose() * X_est.linear();  // estimate relative to truth, in O
  const double axis_dot = X_true.linear().col(2).dot(X_est.linear().col(2));
  const bool flips = spec.symmetry == Symmetry::kBox ||
                     (spec.parts.size() == 1 && spec.parts[0].type == ShapePart::Type::kCylinder);
  e.tilt_deg = std::acos(std::clamp(flips ? std::fabs(axis_dot) : axis_dot, -1.0, 1.0)) * 180.0 / M_PI;
  switch (spec.symmetry) {
    case Symmetry::kBox: {
      // The box's own symmetry group (half turns, and quarter turns about an axis whose two
      // cross extents are equal): the estimate is judged as its nearest equivalent.
      Mat3 nearest = X_est.linear();
      e.rot_deg = AngleDeg(R);
      for (const Mat3& S : BoxSymmetries(spec.bounds.sizes())) {
        const double a = AngleDeg(R * S);
        if (a < e.rot_deg) {
          e.rot_deg = a;
          nearest = X_est.linear() * S;
        }
      }
      e.tilt_deg = std::acos(std::clamp(X_true.linear().col(2).dot(nearest.col(2)), -1.0, 1.0)) * 180.0 / M_PI;
      e.yaw_deg = WrapDeg((Yaw(nearest) - Yaw(X_true.linear())) * 180.0 / M_PI, 180.0);
      break;
    }
    case Symmetry::kAxisymmetric:
      e.rot_deg = e.tilt_deg;
      e.yaw_deg = 0;
      break;
    case Symmetry::kNone:
      e.rot_deg = AngleDeg(R);
      e.yaw_deg = WrapDeg((Yaw(X_est.linear()) - Yaw(X_true.linear())) * 180.0 / M_PI, 360.0);
      break;
  }
  return e;
}

bool Graspable(const ProductSpec& spec, const GraspTolerance& tol) { return spec.GraspWidth() < tol.opening_m; }

bool Localized(const ProductSpec& spec, const PoseError& e, const GraspTolerance& tol) {
  if (!Graspable(spec, tol)) return false;
  if (e.tilt_deg > tol.tilt_deg || e.vertical_m > tol.vertical_m) return false;
  const Eigen::Vector3d s = spec.bounds.sizes();
  const double w = std::min(s.x(), s.y()), l = std::max(s.x(), s.y());
  const double t = e.yaw_deg * M_PI / 180.0;
  const double across = spec.symmetry == Symmetry::kAxisymmetric ? w : w * std::cos(t) + l * std::sin(t);
  return across <= tol.opening_m - 2 * e.horizontal_m;
}

}  // namespace restock
