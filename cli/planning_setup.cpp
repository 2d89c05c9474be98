#include "cli/planning_setup.h"

#include "sim/camera_calibration.h"
#include "sim/planning_scene.h"
#include "sim/task_run.h"

namespace restock {

Renderer& PlanningSetup::renderer() {
  if (sim) return *sim->renderer();
  if (!twin_renderer) twin_renderer = std::make_unique<Renderer>(*gl, *twin);
  return *twin_renderer;
}

PlanningSetup PreparePlanning(const PlanningSetupOptions& options, const std::string& target) {
  const WorldPaths paths = DefaultWorldPaths();
  if (options.backend != "sim")
    if (auto url = ParseRemoteUrl(options.backend); !url.ok()) ThrowInvalid(url.error().message);
  Scenario scenario = LoadScenario(options.scenario, paths.assets_dir);
  if (options.seed) OverrideSeed(scenario, *options.seed);
  PlanningSetup s;
  s.seed = scenario.seed;
  s.gl = std::make_unique<GlContext>();
  const ProductSpec* spec = scenario.catalogs.front().Find(target);
  bool on_tray = false;
  for (const auto& p : scenario.tray) on_tray = on_tray || (p.label == target && p.role == "tray");
  if (!spec || !on_tray)
    ThrowInvalid("--target '" + target + "' is not a tray product of scenario '" + scenario.file + "'");
  s.target_spec = spec;
  // Perception as in `restock recognize`: calibrate the tray camera, then find the target.
  const SceneCalibration calibration = CalibrateScenarioCamera(scenario, 0, paths, *s.gl);
  auto world = World::Build(std::move(scenario), paths);
  if (options.backend == "sim") {
    world->Settle(kSceneSettleS);
    s.sim = std::make_unique<MujocoBackend>(std::move(world), s.gl.get());
  } else {
    // The cell over its links, with a twin of its world: synced to the served simulator's state,
    // or (a real cell sends none) settled as the scenario describes it, for the picture only.
    s.remote = ConnectRemoteCell(options.backend, *world);
    s.twin = std::move(world);
    const Status synced = SyncTwin(*s.remote, *s.twin, options.backend);
    if (!synced.ok() && synced.error().code != ErrorCode::kNotFound) throw RestockError(synced.error());
    s.twin_synced = synced.ok();
    if (!s.twin_synced) s.twin->Settle(kSceneSettleS);
  }
  auto frame = s.robot().CaptureDepth(s.robot().Info().cameras.front().name);
  if (!frame.ok()) throw RestockError(frame.error());
  s.frame = std::move(frame).value();
  const PipelineConfig config = PipelineConfigForWorld({}, s.world());
  auto library = LibraryFromCatalog(s.world().scenario().catalogs.front(), config);
  if (!library.ok()) throw RestockError(library.error());
  auto method = MakeOpransac(options.method);
  if (!method.ok()) throw RestockError(method.error());
  auto scene = SegmentScene(s.frame.image, calibration.X_BC, config);
  if (!scene.ok()) throw RestockError(scene.error());
  auto rec = RecognizeTarget(scene.value(), library.value(), target, calibration.X_BC, *method.value(), config);
  if (!rec.ok()) throw RestockError(rec.error());
  s.recognition = rec.value();
  if (!s.recognition.recognized) return s;  // nothing to plan for; the caller says so
  s.X_BO_perceived.matrix() = s.recognition.X_BO.cast<double>();
  auto joints = s.robot().ReadJointState();
  if (!joints.ok()) throw RestockError(joints.error());
  s.q_start = Eigen::Map<const VecX>(joints.value().position_rad.data(), static_cast<long>(joints.value().position_rad.size()));
  s.collision_world.emplace(MappedCollisionWorld(s.world(), s.robot(), {AroundProduct(*spec, s.X_BO_perceived, kLeftOutPadding)},
                                                 &s.octomap_points));
  return s;
}

}  // namespace restock
