#include "core/geometry/camera.h"

#include <cmath>
#include <limits>

namespace restock {

CameraIntrinsics IntrinsicsFromFovy(int width, int height, double fovy_deg) {
  CameraIntrinsics K;
  K.width = width;
  K.height = height;
  K.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  K.fx = K.fy;  // square pixels: the horizontal field of view follows from the aspect ratio
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

size_t PointCloud::CountFinite() const {
  size_t n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

PointCloud Deproject(const DepthImage& image) {
  const CameraIntrinsics& K = image.intrinsics;
  PointCloud cloud;
  cloud.width = K.width;
  cloud.height = K.height;
  cloud.points.resize(static_cast<size_t>(K.width) * K.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const float z = image.at(u, v);
      auto& p = cloud.points[static_cast<size_t>(v) * K.width + u];
      if (!std::isfinite(z)) {
        p = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      p.x() = static_cast<float>((u + 0.5 - K.cx) / K.fx) * z;
      p.y() = static_cast<float>((v + 0.5 - K.cy) / K.fy) * z;
      p.z() = z;
    }
  }
  return cloud;
}

PointCloud Transform(const PointCloud& cloud_C, const Pose& X_AC) {
  PointCloud out = cloud_C;
  const Eigen::Isometry3f X = X_AC.cast<float>();
  for (auto& p : out.points)
    if (p.allFinite()) p = X * p;
  return out;
}

}  // namespace restock
