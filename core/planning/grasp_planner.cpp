#include "core/planning/grasp_planner.h"

#include <algorithm>
#include <cmath>

namespace restock {
namespace {

// Height of the grasp point above the product's base: as high as the pad allows.
double GraspHeight(const ProductSpec& p, const GraspPlannerConfig& c) {
  const double h = p.bounds.max().z();
  return std::max(c.pad_half_height_m, h - c.top_margin_m - c.pad_half_height_m);
}

std::vector<GraspCandidate> BoxCandidates(const ProductSpec& p, const Pose& X_BO, const GraspPlannerConfig& c) {
  // The centres of the four vertical faces at grasp height, in O; approached along -normal.
  const Vec3 lo = p.bounds.min(), hi = p.bounds.max(), centre = p.bounds.center();
  const double z = GraspHeight(p, c);
  struct Face {
    Vec3 point_O, normal_O;
    double across, depth;  // extents along the closing axis and along the approach
  };
  const double dx = hi.x() - lo.x(), dy = hi.y() - lo.y();
  const std::vector<Face> faces = {{Vec3(hi.x(), centre.y(), z), Vec3::UnitX(), dy, dx},
                                   {Vec3(lo.x(), centre.y(), z), -Vec3::UnitX(), dy, dx},
                                   {Vec3(centre.x(), hi.y(), z), Vec3::UnitY(), dx, dy},
                                   {Vec3(centre.x(), lo.y(), z), -Vec3::UnitY(), dx, dy}};
  const Vec3 centroid_B = X_BO * centre;
  std::vector<std::pair<double, GraspCandidate>> ranked;
  for (const auto& f : faces) {
    const Vec3 p_B = X_BO * f.point_O;
    GraspCandidate g;
    // Approach along the horizontal projection of (centroid - grasp point): into the face.
    g.X_BG = ApproachFrame(p_B, centroid_B - p_B);
    // The TCP goes in past the face so that the pads press the side faces, not their edge.
    g.depth_m = std::min(c.grasp_depth_m, 0.5 * f.depth);
    g.X_BG.translation() += g.depth_m * g.X_BG.linear().col(0);
    g.across_m = f.across;
    g.rule = "box face";
    // The paper's order: closest to the robot base, then highest above the support plane.
    ranked.emplace_back(p_B.norm() - 1e-3 * p_B.z(), g);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<GraspCandidate> out;
  for (auto& r : ranked) out.push_back(r.second);
  return out;
}

std::vector<GraspCandidate> AxisymmetricCandidates(const ProductSpec& p, const Pose& X_BO,
                                                   const GraspPlannerConfig& c) {
  const double radius = 0.5 * (p.bounds.max().x() - p.bounds.min().x());
  const Vec3 axis_B = X_BO * Vec3(0, 0, GraspHeight(p, c));
  Vec3 frontal = axis_B;  // from the base towards the product
  frontal.z() = 0;
  if (frontal.norm() < 1e-6) frontal = Vec3::UnitX();
  frontal.normalize();
  std::vector<double> order = c.inclinations_deg;
  // Near the base a frontal grasp folds the arm onto itself: inclined ones go first.
  if (Vec3(axis_B.x(), axis_B.y(), 0).norm() < c.near_base_m)
    std::stable_sort(order.begin(), order.end(), [](double a, double b) { return std::fabs(a) > std::fabs(b); });
  std::vector<GraspCandidate> out;
  for (double deg : order) {
    const Vec3 approach = Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitZ()) * frontal;
    GraspCandidate g;
    // The near one of the two grasp points on the line of approach through the axis (Figure 15);
    // the TCP goes in to the axis, so the pads close on a diameter and the squeeze cannot push
    // the product out.
    g.X_BG = ApproachFrame(axis_B, approach);
    g.depth_m = radius;
    g.across_m = 2 * radius;
    g.rule = "axisymmetric, inclination " + std::to_string(static_cast<int>(deg)) + " deg";
    out.push_back(g);
  }
  return out;
}

// The candidate pitched down by `deg` about its closing axis y. A box's turns about the TCP: the
// pads close on the same two faces at the same point, the centre of mass stays under them, and
// the palm rises clear of the top (turned about the grasp point on the face, the palm cut 11 mm
// into E's top edge at 50 deg and pressed it at 20 N). An axisymmetric product's TCP stays on the
// axis, as low as a turn about the surface point would put it (depth sin(pitch) lower), so the
// pads close on a diameter (on the chord that turn gave, 9 mm short of K's axis at 50 deg, the
// squeeze pushed K out of the hand) and the wrist reaches as low as before.
GraspCandidate Pitched(const GraspCandidate& g, double deg, Symmetry symmetry) {
  GraspCandidate out = g;
  if (deg == 0) return out;
  out.X_BG.linear() = g.X_BG.linear() * Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
  if (symmetry == Symmetry::kAxisymmetric) out.X_BG.translation().z() -= g.depth_m * std::sin(deg * M_PI / 180);
  out.pitch_deg = deg;
  out.rule += ", pitch " + std::to_string(static_cast<int>(deg)) + " deg";
  return out;
}

}  // namespace

Pose ApproachFrame(const Vec3& p_B, const Vec3& approach_B) {
  Vec3 x = approach_B;
  x.z() = 0;
  x.normalize();
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(2) = Vec3::UnitZ();
  X.linear().col(1) = Vec3::UnitZ().cross(x);
  X.translation() = p_B;
  return X;
}

Expected<std::vector<GraspCandidate>> GraspCandidates(const ProductSpec& p, const Pose& X_BO,
                                                      const GraspPlannerConfig& c) {
  if (!X_BO.matrix().allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "grasp planner: the pose of '" + p.label + "' is not finite");
  if (!(c.grasp_depth_m >= 0) || !std::isfinite(c.grasp_depth_m))
    return MakeError(ErrorCode::kInvalidArgument, "grasp planner: grasp_depth_m = " + std::to_string(c.grasp_depth_m) +
                                                      " must be finite and not negative");
  std::vector<GraspCandidate> all;
  switch (p.symmetry) {
    case Symmetry::kBox: all = BoxCandidates(p, X_BO, c); break;
    case Symmetry::kAxisymmetric: all = AxisymmetricCandidates(p, X_BO, c); break;
    case Symmetry::kNone: {
      if (!p.X_OG)
        return MakeError(ErrorCode::kInvalidArgument, "grasp planner: '" + p.label + "' has no symmetry and no grasp_frame");
      GraspCandidate g;
      g.X_BG = X_BO * *p.X_OG;
      g.across_m = p.GraspWidth();
      g.rule = "fixed grasp frame";
      all.push_back(g);
      break;
    }
  }
  std::vector<GraspCandidate> out;
  for (const auto& g : all) {
    if (g.across_m > c.gripper_opening_m - c.clearance_m) continue;
    if (p.symmetry == Symmetry::kNone) {
      out.push_back(g);
      continue;
    }
    for (double deg : c.pitches_deg) out.push_back(Pitched(g, deg, p.symmetry));
  }
  return out;
}

Expected<GraspCandidate> PlanGrasp(const ProductSpec& p, const Pose& X_BO,
                                   const std::function<bool(const Pose& X_BG)>& feasible, const GraspPlannerConfig& c) {
  auto candidates = GraspCandidates(p, X_BO, c);
  if (!candidates.ok()) return candidates.error();
  for (const auto& g : candidates.value())
    if (feasible(g.X_BG)) return g;
  return MakeError(ErrorCode::kNotFound, "grasp planner: none of the " + std::to_string(candidates.value().size()) +
                                             " grasps of '" + p.label + "' that fit the " +
                                             std::to_string(c.gripper_opening_m * 1000) +
                                             " mm gripper is reachable and collision-free");
}

}  // namespace restock
