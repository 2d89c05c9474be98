#include "core/perception/resting_poses.h"

#include <algorithm>
#include <limits>
#include <cmath>

#include "core/perception/icp.h"

namespace restock {
namespace {

// Side faces: normals within 60 deg of horizontal give the yaw; steeper ones are the top.
constexpr float kSideNormalMaxUp = 0.5f;
// The cluster's top: this quantile of its heights, so a few flying points above it do not count.
constexpr double kTopQuantile = 0.98;

// A rotation taking model axis `axis` (0, 1, 2), signed, to `up` and the next axis to `ahead`.
Eigen::Matrix3f RestOn(int axis, float sign, const Eigen::Vector3f& up, const Eigen::Vector3f& ahead) {
  Eigen::Matrix3f from, to;
  from.col(0) = sign * Eigen::Vector3f::Unit(axis);
  from.col(1) = Eigen::Vector3f::Unit((axis + 1) % 3);
  from.col(2) = from.col(0).cross(from.col(1));
  to.col(0) = up;
  to.col(1) = ahead;
  to.col(2) = up.cross(ahead);
  return to * from.transpose();
}

// The yaw of the cluster's side faces about `up`, modulo 90 deg (a box's faces are 90 deg apart):
// the circular mean of four times each side normal's azimuth.
float SideFaceYaw(const OrientedCloud& cluster, const Eigen::Vector3f& up, const Eigen::Vector3f& e1,
                  const Eigen::Vector3f& e2) {
  double c = 0, s = 0;
  for (const auto& n : cluster.normals) {
    if (std::fabs(n.dot(up)) > kSideNormalMaxUp) continue;
    const double azimuth = std::atan2(n.dot(e2), n.dot(e1));
    c += std::cos(4 * azimuth), s += std::sin(4 * azimuth);
  }
  return static_cast<float>(std::atan2(s, c) / 4);
}

}  // namespace

std::vector<Eigen::Matrix4f> RestingPoseStarts(const OrientedCloud& model, const OrientedCloud& cluster,
                                               const Viewpoint& view, const RestingStartsConfig& config) {
  std::vector<Eigen::Matrix4f> starts;
  if (!config.enabled || !view.support_plane || model.size() < 3 || cluster.size() < 3 ||
      cluster.normals.size() != cluster.size())
    return starts;
  const Eigen::Vector3f up = view.support_plane->head<3>();
  const float d = view.support_plane->w();
  std::vector<float> heights;
  heights.reserve(cluster.size());
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : cluster.points) {
    heights.push_back(up.dot(p) + d);
    centroid += p / static_cast<float>(cluster.size());
  }
  const size_t top_at = static_cast<size_t>(kTopQuantile * static_cast<double>(heights.size() - 1));
  std::nth_element(heights.begin(), heights.begin() + static_cast<long>(top_at), heights.end());
  const float top = heights[top_at];
  // A horizontal basis, and the side faces' yaw in it.
  const Eigen::Vector3f a = std::fabs(up.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f e1 = (a - a.dot(up) * up).normalized();
  const Eigen::Vector3f e2 = up.cross(e1);
  const float yaw0 = SideFaceYaw(cluster, up, e1, e2);
  Eigen::AlignedBox3f box;
  for (const auto& p : model.points) box.extend(p);
  IcpConfig settle;
  settle.max_correspondence_m = config.settle_distance_m;
  settle.outlier_threshold_m = config.settle_distance_m;
  settle.max_iterations = config.settle_iterations;
  for (int axis = 0; axis < 3; ++axis) {
    // Standing this way up the model is as tall as its extent along the axis.
    if (std::fabs(box.sizes()[axis] - top) > config.height_tolerance_m) continue;
    for (float sign : {1.0f, -1.0f})
      for (int quarter = 0; quarter < 4; ++quarter) {
        const float yaw = yaw0 + static_cast<float>(quarter * M_PI / 2);
        const Eigen::Vector3f ahead = std::cos(yaw) * e1 + std::sin(yaw) * e2;
        Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
        X.linear() = RestOn(axis, sign, up, ahead);
        // Down on the plane: the model's lowest point on it.
        float lowest = 1e9f;
        for (const auto& p : model.points) lowest = std::min(lowest, up.dot(X.linear() * p));
        X.translation() = centroid - (up.dot(centroid) + d) * up - lowest * up;
        // Slid along the plane until the side the camera would see is centred on the cluster.
        for (int pass = 0; pass < 3; ++pass) {
          const OrientedCloud seen = VisibleSide(model, X.matrix(), view);
          Eigen::Vector3f mean = Eigen::Vector3f::Zero();
          for (const auto& p : seen.points) mean += (X * p) / static_cast<float>(seen.size());
          const Eigen::Vector3f shift = centroid - mean;
          X.translation() += shift - up.dot(shift) * up;
        }
        auto settled = RefineIcp(VisibleSide(model, X.matrix(), view), cluster, X.matrix(), settle);
        starts.push_back(settled.ok() ? settled.value().X_CM : X.matrix());
      }
  }
  return starts;
}

Eigen::Matrix4f RestOnSupport(const OrientedCloud& model, const Eigen::Matrix4f& X_CM, const Viewpoint& view) {
  if (!view.support_plane || model.points.empty()) return X_CM;
  const Eigen::Vector3f up = view.support_plane->head<3>();
  const Eigen::Vector3f up_M = X_CM.topLeftCorner<3, 3>().transpose() * up;  // the normal in the model's frame
  float lowest = std::numeric_limits<float>::max();
  for (const auto& p : model.points) lowest = std::min(lowest, up_M.dot(p));
  const float height = lowest + up.dot(X_CM.topRightCorner<3, 1>()) + view.support_plane->w();
  Eigen::Matrix4f X = X_CM;
  X.topRightCorner<3, 1>() -= height * up;
  return X;
}

}  // namespace restock
