#include "sim/sensors/ground_truth.h"

#include <cmath>

namespace restock {

namespace {

// A pose from MuJoCo's position (3) and row-major rotation (9) arrays.
Pose PoseOf(const mjtNum* pos, const mjtNum* mat) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(pos);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

}  // namespace

int ProductBody(const World& world, const std::string& instance) {
  std::string known;
  for (const auto& p : world.ids().products) {
    if (p.instance == instance) return p.body;
    known += (known.empty() ? "" : ", ") + p.instance;
  }
  ThrowInvalid("no product instance '" + instance + "' in the world (its products: " + known + ")");
}

Pose BodyPose(const World& world, int body) {
  return PoseOf(world.data()->xpos + 3 * body, world.data()->xmat + 9 * body);
}

Pose SitePose(const World& world, int site) {
  return PoseOf(world.data()->site_xpos + 3 * site, world.data()->site_xmat + 9 * site);
}

std::vector<ProductTruth> TrueProductPoses(const World& world) {
  const mjData* d = world.data();
  std::vector<ProductTruth> out;
  for (const auto& p : world.ids().products) {
    ProductTruth t{p.instance, p.label, p.role, p.set_id,
                   PoseFromPosQuat(d->xpos + 3 * p.body, d->xquat + 4 * p.body)};
    out.push_back(t);
  }
  return out;
}

std::vector<const ProductSpec*> TrueProductSpecs(const World& world) {
  const Scenario& s = world.scenario();
  std::vector<const ProductSpec*> specs;
  for (const auto* list : {&s.tray, &s.shelf})
    for (const auto& p : *list) specs.push_back(&SpecOf(p, s.catalogs));
  return specs;
}

std::vector<int> InstanceLabels(const World& world, const SegmentationImage& seg) {
  std::vector<int> body_to_instance(world.model()->nbody, -1);
  const auto& products = world.ids().products;
  for (size_t i = 0; i < products.size(); ++i) body_to_instance[products[i].body] = static_cast<int>(i);
  std::vector<int> labels(seg.body.size(), -1);
  for (size_t i = 0; i < seg.body.size(); ++i)
    if (seg.body[i] >= 0) labels[i] = body_to_instance[seg.body[i]];
  return labels;
}

namespace {

nlohmann::json PoseJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"matrix_row_major", ToRowMajor(X)},
          {"position_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

nlohmann::json SceneRecord(const World& world, const std::vector<CameraIntrinsics>& intrinsics) {
  const Scenario& s = world.scenario();
  nlohmann::json j;
  j["scenario"] = {{"file", s.file}, {"name", s.name}, {"seed", s.seed}, {"object_set", s.object_set},
                   {"min_distance_m", s.min_distance_m}, {"tray_draw", s.layout_draw},
                   {"rejected_draws", s.rejected_draws}, {"reach_checked", s.reach_check}};
  j["frames"] = "all poses are X_B*: in the robot base frame B (x forward, z up, floor at z = " +
                std::to_string(world.layout().floor_z) + " m)";
  const mjData* d = world.data();
  nlohmann::json cams = nlohmann::json::array();
  for (size_t c = 0; c < s.cameras.size(); ++c) {
    const int id = world.ids().camera[c];
    // MuJoCo's camera frame looks along -z with +y up; report the optical frame (+z fwd, +y down).
    Pose X_BC = Pose::Identity();
    Mat3 R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = d->cam_xmat[9 * id + 3 * r + k];
    X_BC.linear() << R.col(0), -R.col(1), -R.col(2);
    X_BC.translation() = Vec3(d->cam_xpos[3 * id], d->cam_xpos[3 * id + 1], d->cam_xpos[3 * id + 2]);
    const CameraIntrinsics& K = intrinsics[c];
    // Distances from the camera to every tray product's centroid (section 2.3.4: 0.3 to 0.9 m).
    double nearest = INFINITY, farthest = 0;
    const auto truths = TrueProductPoses(world);
    const auto specs = TrueProductSpecs(world);
    for (size_t i = 0; i < truths.size(); ++i) {
      const ProductTruth& t = truths[i];
      if (t.role == "shelf") continue;
      const ProductSpec& spec = *specs[i];
      const double dist = (t.X_BO * spec.bounds.center() - X_BC.translation()).norm();
      nearest = std::min(nearest, dist);
      farthest = std::max(farthest, dist);
    }
    cams.push_back({{"name", s.cameras[c].name},
                    {"intrinsics", {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy},
                                    {"cx", K.cx}, {"cy", K.cy}, {"fovy_deg", s.cameras[c].fovy_deg}}},
                    {"X_BC", PoseJson(X_BC)},
                    {"optical_frame", "+z forward, +x right, +y down"},
                    {"nearest_tray_product_m", nearest},
                    {"farthest_tray_product_m", farthest}});
  }
  j["cameras"] = cams;
  nlohmann::json products = nlohmann::json::array();
  for (const auto& t : TrueProductPoses(world)) {
    products.push_back({{"instance", t.instance}, {"label", t.label}, {"set", t.set_id},
                        {"role", t.role}, {"X_BO", PoseJson(t.X_BO)}});
  }
  j["products"] = products;
  return j;
}

}  // namespace restock
