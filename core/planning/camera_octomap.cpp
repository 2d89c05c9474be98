#include "core/planning/camera_octomap.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "core/geometry/camera.h"
#include "core/geometry/depth_filters.h"

namespace restock {

LeftOutBox AroundProduct(const ProductSpec& spec, const Pose& X_BO, double padding_m) {
  LeftOutBox b;
  b.X_BK = X_BO;
  b.X_BK.translation() = X_BO * spec.bounds.center();
  b.half_extents = spec.bounds.sizes() / 2 + Vec3::Constant(padding_m);
  return b;
}

Expected<size_t> UpdateOctomapFromCamera(CollisionWorld& world, RobotBackend& backend, const std::string& camera,
                                         const VecX& q, const CameraOctomapConfig& c) {
  const BackendInfo info = backend.Info();
  const CameraInfo* cam = nullptr;
  for (const auto& k : info.cameras)
    if (k.name == camera) cam = &k;
  if (!cam) return MakeError(ErrorCode::kNotFound, "octomap: the backend has no camera '" + camera + "'");
  auto frame = backend.CaptureDepth(camera);
  if (!frame.ok()) return frame.error();
  DepthImage image = std::move(frame.value().image);
  // Flying pixels between the arm and the room would be obstacles in free space next to the arm.
  if (c.speckle_max_px > 0) FilterSpeckles(image, c.speckle_max_px, c.speckle_jump_m);
  const PointCloud cloud_B = Transform(Deproject(image), cam->X_BC_nominal);
  // One point per half-resolution cell: the tree would merge them anyway, and ray casting costs
  // per point.
  const double cell = c.resolution_m / 2;
  std::vector<std::pair<Pose, Vec3>> X_KB;  // each left-out box's inverse pose and half extents
  for (const auto& b : c.left_out) X_KB.emplace_back(b.X_BK.inverse(), b.half_extents);
  // Any cloud of points (the camera's float ones or another scan's), without copying it first.
  auto thinned = [&](const auto& cloud, const Vec3& eye) {
    std::unordered_set<uint64_t> seen;
    SensorScan scan{{}, eye};
    for (const auto& p : cloud) {
      const Vec3 x = p.template cast<double>();
      if (!x.allFinite() || (x - eye).norm() > c.max_range_m) continue;
      const bool left_out = std::any_of(X_KB.begin(), X_KB.end(), [&](const auto& box) {
        return ((box.first * x).cwiseAbs() - box.second).maxCoeff() <= 0;
      });
      if (left_out) continue;
      const auto key = [&](double v) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / cell)) & 0x1fffff); };
      if (seen.insert(key(x.x()) | key(x.y()) << 21 | key(x.z()) << 42).second) scan.points_B.push_back(x);
    }
    return scan;
  };
  std::vector<SensorScan> scans = {thinned(cloud_B.points, cam->X_BC_nominal.translation())};
  if (scans.front().points_B.empty())
    return MakeError(ErrorCode::kInvalidArgument, "octomap: camera '" + camera + "' gave no finite point within " +
                                                      std::to_string(c.max_range_m) + " m");
  for (const SensorScan& other : c.also) scans.push_back(thinned(other.points_B, other.sensor_B));
  return world.SetOctomap(scans, c.resolution_m, q, c.robot_padding_m, c.fixture_padding_m, c.robot_depth_padding_m);
}

}  // namespace restock
