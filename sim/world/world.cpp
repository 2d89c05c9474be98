#include "sim/world/world.h"

#include "sim/scenario/repository_root.h"
#include "sim/world/box_box_contacts.h"
#include "sim/world/chain_from_mjcf.h"
#include "sim/scenario/domain_randomization.h"
#include "sim/world/model_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace restock {
namespace {

// The id of a named object the world needs; `field` says who asked for it, for the error.
int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& field) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw RestockError(MakeError(ErrorCode::kNotFound, field + ": the model has no " +
                                                           std::string(mju_type2Str(type)) + " named '" + name + "'"));
  return id;
}

// A joint of the description: it must exist, be of `type`, and have an actuator of its name
// driving it.
int RequireDrivenJoint(const mjModel* m, const std::string& name, mjtJoint type, const std::string& field,
                       int* actuator) {
  const int j = RequireId(m, mjOBJ_JOINT, name, field);
  if (m->jnt_type[j] != type)
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                                 field + ": joint '" + name + "' is not a " +
                                     (type == mjJNT_HINGE ? "hinge" : "slide") + " joint"));
  *actuator = RequireId(m, mjOBJ_ACTUATOR, name, field);
  if (m->actuator_trntype[*actuator] != mjTRN_JOINT || m->actuator_trnid[2 * *actuator] != j)
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                                 field + ": actuator '" + name + "' does not drive joint '" + name + "'"));
  return j;
}

// Looks up every name of the robot description in the compiled model.
void ResolveRobot(const mjModel* m, const RobotDescription& r, WorldIds& ids) {
  const std::string where = r.file + ": ";
  for (size_t i = 0; i < r.dof(); ++i) {
    int a = -1;
    const int j = RequireDrivenJoint(m, r.joints[i], mjJNT_HINGE, where + "arm.joints[" + std::to_string(i) + "]", &a);
    ids.arm_qpos.push_back(m->jnt_qposadr[j]);
    ids.arm_dof.push_back(m->jnt_dofadr[j]);
    ids.arm_actuator.push_back(a);
  }
  for (int k = 0; k < 2; ++k) {
    const std::string side = "[" + std::to_string(k) + "]";
    const int j = RequireDrivenJoint(m, r.finger_joints[k], mjJNT_SLIDE, where + "gripper.finger_joints" + side,
                                     &ids.finger_actuator[k]);
    ids.finger_joint[k] = j;
    ids.finger_qpos[k] = m->jnt_qposadr[j];
    ids.finger_dof[k] = m->jnt_dofadr[j];
    ids.pad_geom[k] = RequireId(m, mjOBJ_GEOM, r.pad_geoms[k], where + "gripper.pad_geoms" + side);
    ids.pad_site[k] = RequireId(m, mjOBJ_SITE, r.pad_sites[k], where + "gripper.pad_sites" + side);
  }
  for (int k = 0; k < 4; ++k)
    ids.proximity_site[k] =
        RequireId(m, mjOBJ_SITE, r.proximity_sites[k], where + "tool.proximity_sites[" + std::to_string(k) + "]");
  ids.tcp_site = RequireId(m, mjOBJ_SITE, r.tcp_site, where + "tool.tcp_site");
  ids.base_body = RequireId(m, mjOBJ_BODY, r.base_body, where + "arm.base_body");
  // The arm's joints are the chain's from base to TCP, in that order (the planner's q is the
  // world's).
  auto chain = ChainFromModel(m, r.base_body, {r.tcp_site});
  if (!chain.ok()) throw RestockError(MakeError(chain.error().code, where + chain.error().message));
  std::string found;
  for (const auto& j : chain.value().joints) found += (found.empty() ? "" : ", ") + j.name;
  std::string listed;
  for (const auto& j : r.joints) listed += (listed.empty() ? "" : ", ") + j;
  if (found != listed)
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                                 where + "arm.joints: [" + listed + "], but the chain from '" + r.base_body + "' to '" +
                                     r.tcp_site + "' has [" + found + "]"));
  RequireId(m, mjOBJ_SITE, r.flange_site, where + "tool.flange_site");
  // The speed limits (the MJCF's numeric max_velocity, in arm order) cover every arm joint.
  const int vel = mj_name2id(m, mjOBJ_NUMERIC, "max_velocity");
  if (vel >= 0 && m->numeric_size[vel] != static_cast<int>(r.dof()))
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                                 where + "the MJCF's numeric 'max_velocity' has " +
                                     std::to_string(m->numeric_size[vel]) + " values for " +
                                     std::to_string(r.dof()) + " arm joints"));
  ids.gripper_body = RequireId(m, mjOBJ_BODY, r.gripper_body, where + "gripper.body");
}

// A private temporary folder for the generated MJCF, removed when it goes out of scope.
struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/restock_world_XXXXXX";
    if (!mkdtemp(tmpl)) throw RestockError(MakeError(ErrorCode::kUnavailable, "cannot create a temporary folder"));
    path = tmpl;
  }
  ~TempDir() { std::error_code ec; std::filesystem::remove_all(path, ec); }
  std::string path;
};

// Compiles MJCF text from a file in `dir` (includes and meshes resolve relative to it).
mjModel* CompileXml(const std::string& xml, const std::string& dir) {
  const std::string path = dir + "/world.xml";
  { std::ofstream(path) << xml; }
  char error[1024] = "";
  InstallBoxBoxGuard();
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw RestockError(MakeError(ErrorCode::kParseError, std::string("MuJoCo: ") + error));
  return m;
}

}  // namespace

WorldPaths DefaultWorldPaths() { return {(std::filesystem::path(RepositoryRoot()) / "assets").string()}; }

std::unique_ptr<World> World::Build(Scenario scenario, const WorldPaths& paths,
                                    const FixtureLayout& layout) {
  std::unique_ptr<World> w(new World());
  w->layout_ = LayoutFor(scenario, layout);
  PlaceProducts(scenario, w->layout_);
  ApplyRandomization(scenario, w->layout_);
  w->scenario_ = std::move(scenario);
  const TempDir dir;
  w->model_.reset(CompileXml(BuildWorldXml(w->scenario_, w->layout_, paths, dir.path), dir.path));
  // Before mj_makeData: a robot MJCF's <size> may ask for more than MuJoCo's int sizes hold.
  if (Status s = CheckModelSizes(w->model_.get(), "the world of " + w->scenario_.file + " (robot " + w->robot().mjcf + ")");
      !s.ok())
    throw RestockError(s.error());
  w->data_.reset(mj_makeData(w->model_.get()));
  const mjModel* m = w->model_.get();
  WorldIds& ids = w->ids_;
  ResolveRobot(m, w->robot(), ids);
  // A drawn pad friction is the pad-product contact's: the pad's priority makes MuJoCo take it.
  if (w->scenario_.drawn.pad_friction > 0)
    for (int k = 0; k < 2; ++k) {
      w->model_->geom_priority[ids.pad_geom[k]] = 1;
      w->model_->geom_friction[3 * ids.pad_geom[k]] = w->scenario_.drawn.pad_friction;
    }
  for (const auto& cam : w->scenario_.cameras) {
    ids.camera.push_back(RequireId(m, mjOBJ_CAMERA, cam.name, "camera"));
    ids.camera_mount.push_back(m->body_mocapid[RequireId(m, mjOBJ_BODY, CameraMountName(cam.name), "camera mount")]);
  }
  // The start configuration must respect the joint limits the model declares.
  const RobotDescription& robot = w->robot();
  if (w->scenario_.initial_joints_rad.size() != robot.dof())
    ThrowInvalid(w->scenario_.file + ": " + std::to_string(w->scenario_.initial_joints_rad.size()) +
                 " initial joints for the " + std::to_string(robot.dof()) + " of " + robot.file);
  for (size_t i = 0; i < robot.dof(); ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, robot.joints[i].c_str());
    const double q = w->scenario_.initial_joints_rad[i];
    if (q < m->jnt_range[2 * j] || q > m->jnt_range[2 * j + 1])
      throw RestockError(MakeError(ErrorCode::kInvalidArgument,
          w->scenario_.file + ": field 'robot.initial_joints_deg[" + std::to_string(i) + "]': joint " +
          robot.joints[i] + " at " + std::to_string(q * 180 / M_PI) + " deg is outside [" +
          std::to_string(m->jnt_range[2 * j] * 180 / M_PI) + ", " +
          std::to_string(m->jnt_range[2 * j + 1] * 180 / M_PI) + "]"));
  }
  auto add_products = [&](const std::vector<ProductPlacement>& list) {
    for (const auto& p : list)
      ids.products.push_back({p.instance, p.label, p.role, p.set_id,
                              RequireId(m, mjOBJ_BODY, ProductBodyName(p.instance), "product")});
  };
  add_products(w->scenario_.tray);
  add_products(w->scenario_.shelf);
  w->Reset();
  return w;
}

void World::Reset() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (size_t i = 0; i < ids_.arm_qpos.size(); ++i) {
    d->qpos[ids_.arm_qpos[i]] = scenario_.initial_joints_rad[i];
    d->ctrl[ids_.arm_actuator[i]] = scenario_.initial_joints_rad[i];
  }
  for (int k = 0; k < 2; ++k) d->qpos[ids_.finger_qpos[k]] = m->jnt_range[2 * ids_.finger_joint[k] + 1];  // open
  mj_forward(m, d);
}

void World::SetTorsionalFriction(int geom, double mu_torsion_m) {
  if (geom < 0 || geom >= model_->ngeom || !(mu_torsion_m >= 0) || !std::isfinite(mu_torsion_m))
    ThrowInvalid("torsional friction " + std::to_string(mu_torsion_m) + " m for geom " + std::to_string(geom) +
                 " (the model has " + std::to_string(model_->ngeom) + ")");
  model_->geom_friction[3 * geom + 1] = mu_torsion_m;
}

void World::SetCollisionMasks(int geom, int contype, int conaffinity) {
  if (geom < 0 || geom >= model_->ngeom)
    ThrowInvalid("collision masks for geom " + std::to_string(geom) + " (the model has " +
                 std::to_string(model_->ngeom) + ")");
  model_->geom_contype[geom] = contype;
  model_->geom_conaffinity[geom] = conaffinity;
}

void World::Settle(double seconds) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const int steps = static_cast<int>(seconds / m->opt.timestep);
  for (int s = 0; s < steps; ++s) {
    // Hold the arm with gravity compensation, as the robot controller does.
    for (int dof : ids_.arm_dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    mj_step(m, d);
  }
  d->time = 0;  // the scenario starts once products rest: readings are stamped from here
}

}  // namespace restock
