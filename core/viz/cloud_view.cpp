#include "core/viz/cloud_view.h"

namespace restock {

Image ViewClouds(const std::vector<CloudLayer>& layers, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                 const std::string& title, int width, int height, int point_radius_px) {
  SplatView view;
  view.intrinsics = IntrinsicsFromFovy(width, height, 45);
  view.X_FV = LookAt(eye, target);
  view.point_radius_px = point_radius_px;
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgb> colours;
  for (const auto& layer : layers) {
    points.insert(points.end(), layer.points.begin(), layer.points.end());
    colours.insert(colours.end(), layer.points.size(), layer.colour);
  }
  Image img = SplatPoints(points, colours, view);
  DrawText(img, 10, 10, title, {0, 0, 0}, 2);
  return img;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (const auto& p : points)
    if (p.allFinite()) {
      sum += p.cast<double>();
      ++n;
    }
  return n ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
}

}  // namespace restock
