#include "sim/task/camera_calibration.h"

#include "sim/sensors/ground_truth.h"
#include "sim/task/scene_capture.h"

namespace restock {

SceneCalibration CalibrateScenarioCamera(const Scenario& scenario, int camera_index, const WorldPaths& paths,
                                         GlContext& gl) {
  // The same cameras, nothing but the reference box on the tray and the shelf empty.
  Scenario cal = scenario;
  cal.name = scenario.name + ":calibration";
  cal.random_product_count = 0;
  cal.occlusion.reset();
  cal.shelf.clear();
  ProductPlacement box;
  box.instance = box.label = "G";
  box.set_id = 2;
  box.role = "reference";
  // The installer stands the box 0.47 m in front of the camera and 5 cm to the side, on the
  // deck (for the default tray camera: at (0.55, 0.05)), wherever the camera is mounted.
  const CameraConfig& camera = scenario.cameras.at(camera_index);
  const Eigen::Vector2d ahead = (camera.look_at - camera.position).head<2>().normalized();
  box.fixed_xy = camera.position.head<2>() + 0.47 * ahead + 0.05 * Eigen::Vector2d(ahead.y(), -ahead.x());
  box.fixed_yaw_deg = 35;
  cal.tray = {box};
  cal.require_visible = false;
  if (std::none_of(cal.catalogs.begin(), cal.catalogs.end(), [](const ProductCatalog& c) { return c.set_id == 2; })) {
    auto set2 = LoadCatalog(CatalogPath(paths.assets_dir, 2));
    if (!set2.ok()) throw RestockError(set2.error());
    cal.catalogs.push_back(std::move(set2).value());
  }
  const SceneCapture capture = CaptureScene(std::move(cal), paths, gl, camera_index, 0.3);
  const MujocoBackend& backend = *capture.backend;
  const CameraInfo& cam = backend.Info().cameras.at(camera_index);
  ReferenceBox ref;
  const ProductSpec& spec = SpecOf(backend.world().scenario().tray.at(0), backend.world().scenario().catalogs);
  ref.size = spec.bounds.sizes();
  ref.X_BO = TrueProductPoses(backend.world()).at(0).X_BO;  // the installer measured where it stands
  auto estimate = CalibrateCamera(Deproject(capture.frame.image), ref, cam.X_BC_nominal);
  if (!estimate.ok())
    throw RestockError(MakeError(estimate.error().code, "calibrating camera '" + cam.name + "': " + estimate.error().message));
  SceneCalibration out;
  out.X_BC = estimate.value().X_BC;
  out.X_BC_nominal = cam.X_BC_nominal;
  const Pose X_true = LookAt(scenario.cameras.at(camera_index).position, scenario.cameras.at(camera_index).look_at);
  out.trans_error_m = (out.X_BC.translation() - X_true.translation()).norm();
  out.rot_error_deg = Eigen::AngleAxisd(out.X_BC.linear().transpose() * X_true.linear()).angle() * 180.0 / M_PI;
  return out;
}

}  // namespace restock
