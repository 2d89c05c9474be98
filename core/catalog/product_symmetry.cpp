#include "core/catalog/product_symmetry.h"

#include <Eigen/Geometry>

namespace restock {

std::vector<Mat3> BoxSymmetries(const Vec3& size) {
  std::vector<Mat3> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 S = Mat3::Zero();
      for (int r = 0; r < 3; ++r) S(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (S.determinant() < 0 || S.isIdentity()) continue;
      if (((S.cwiseAbs() * size) - size).cwiseAbs().maxCoeff() <= 0.001) out.push_back(S);
    }
  return out;
}

Pose UprightEquivalent(const ProductSpec& spec, const Pose& X_BO) {
  std::vector<Mat3> group;
  if (spec.symmetry == Symmetry::kBox) group = BoxSymmetries(spec.bounds.sizes());
  const bool plain_cylinder = spec.symmetry == Symmetry::kAxisymmetric && spec.parts.size() == 1 &&
                              spec.parts[0].type == ShapePart::Type::kCylinder;
  if (plain_cylinder) group.push_back(Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix());
  const Vec3 c = spec.bounds.center();
  Pose best = X_BO;
  for (const Mat3& S : group) {
    // X' (p) = X (c + S (p - c)): the same occupied space, the axes turned by S.
    Pose X = X_BO;
    X.linear() = X_BO.linear() * S;
    X.translation() = X_BO * c - X.linear() * c;
    if (X.linear()(2, 2) > best.linear()(2, 2) + 1e-9) best = X;
  }
  return best;
}

}  // namespace restock
