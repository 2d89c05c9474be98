#include "core/geometry/pose.h"

#include <cmath>

namespace restock {

std::array<double, 16> ToRowMajor(const Pose& X) {
  std::array<double, 16> out{};
  const Eigen::Matrix4d M = X.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = M(r, c);
  return out;
}

Pose PoseFromXyzYaw(const Vec3& p, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

Pose PoseFromPosQuat(const double pos[3], const double q[4]) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Vec3(pos[0], pos[1], pos[2]);
  return X;
}

Pose LookAt(const Vec3& p_WC, const Vec3& p_WT) {
  const Vec3 z = (p_WT - p_WC).normalized();
  Vec3 x = z.cross(Vec3::UnitZ());  // right = forward x up; image y then points down
  if (x.norm() < 1e-9) x = Vec3::UnitX();  // looking straight down or up: pick world x as right
  x.normalize();
  const Vec3 y = z.cross(x);
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_WC;
  return X;
}

}  // namespace restock
