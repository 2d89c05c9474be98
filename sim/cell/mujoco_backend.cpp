#include "sim/cell/mujoco_backend.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/sensors/depth_noise.h"
#include "sim/sensors/ground_truth.h"
#include "sim/sensors/proximity_rays.h"

namespace restock {
namespace {

// Gripper opening loop: a stiff spring on each finger, force-limited like the real drive.
constexpr double kFingerKp = 2000.0;   // N/m
constexpr double kFingerKd = 40.0;     // N s/m
constexpr double kFingerMaxForce = 40.0;  // N, the finger motors' ctrlrange

BackendInfo DescribeRobot(const World& w, const TaxelGrid& taxels) {
  const mjModel* m = w.model();
  BackendInfo info;
  const int vel = mj_name2id(m, mjOBJ_NUMERIC, "max_velocity");
  const RobotDescription& robot = w.robot();
  for (size_t i = 0; i < robot.dof(); ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, robot.joints[i].c_str());
    JointInfo ji;
    ji.name = robot.joints[i];
    ji.lower_rad = m->jnt_range[2 * j];
    ji.upper_rad = m->jnt_range[2 * j + 1];
    ji.max_velocity_rad_s = vel >= 0 ? m->numeric_data[m->numeric_adr[vel] + i] : 1.0;
    info.joints.push_back(ji);
  }
  for (size_t c = 0; c < w.scenario().cameras.size(); ++c) {
    const CameraConfig& cfg = w.scenario().cameras[c];
    CameraInfo ci;
    ci.name = cfg.name;
    ci.intrinsics = IntrinsicsFromFovy(cfg.width, cfg.height, cfg.fovy_deg);
    ci.X_BC_nominal = NominalCameraPose(cfg);
    ci.min_range_m = cfg.noise.min_range_m;
    ci.max_range_m = cfg.noise.max_range_m;
    info.cameras.push_back(ci);
  }
  for (int k = 0; k < 4; ++k) {
    ProximityInfo p;
    p.name = "prox" + std::to_string(k + 1);  // as numbered in the paper's Figure 19
    p.frame = robot.proximity_sites[k];
    p.max_range_m = w.scenario().proximity.max_range_m;
    p.out_of_range_value_m = w.scenario().proximity.out_of_range_value_m;
    info.proximity.push_back(p);
  }
  info.command_period_s = 0.02;
  // Opening = qL + qR: the two finger joints' upper limits.
  const auto& fingers = w.ids().finger_joint;
  info.gripper_max_opening_m = m->jnt_range[2 * fingers[0] + 1] + m->jnt_range[2 * fingers[1] + 1];
  info.gripper_max_force_n = kFingerMaxForce;
  info.taxel_rows = taxels.rows;
  info.taxel_cols = taxels.cols;
  info.taxel_pitch_m = taxels.pitch_m;
  return info;
}

// NaN squares (or one rectangle) over a depth image, at places drawn from `rng`.
void DropRegions(DepthImage& image, const MujocoBackend::DepthDropout& dropout, std::mt19937_64& rng) {
  const int w = image.intrinsics.width, h = image.intrinsics.height;
  auto clear = [&](int u0, int v0, int u1, int v1) {
    for (int v = std::max(0, v0); v < std::min(h, v1); ++v)
      for (int u = std::max(0, u0); u < std::min(w, u1); ++u)
        image.depth_m[static_cast<size_t>(v) * w + u] = std::numeric_limits<float>::quiet_NaN();
  };
  if (dropout.rect) clear((*dropout.rect)[0], (*dropout.rect)[1], (*dropout.rect)[2], (*dropout.rect)[3]);
  for (int k = 0; k < dropout.regions; ++k) {
    const int u = std::uniform_int_distribution<int>(0, std::max(0, w - 1))(rng);
    const int v = std::uniform_int_distribution<int>(0, std::max(0, h - 1))(rng);
    clear(u - dropout.size_px / 2, v - dropout.size_px / 2, u + dropout.size_px / 2, v + dropout.size_px / 2);
  }
}

}  // namespace

MujocoBackend::MujocoBackend(std::unique_ptr<World> world, GlContext* gl)
    : world_(std::move(world)), gl_(gl), depth_rng_(world_->scenario().seed ^ 0x9e3779b97f4a7c15ull),
      proximity_rng_(world_->scenario().seed ^ 0xc2b2ae3d27d4eb4full) {
  info_ = DescribeRobot(*world_, taxels_);
  const mjData* d = world_->data();
  for (int adr : world_->ids().arm_qpos) setpoint_to_.push_back(d->qpos[adr]);
  setpoint_from_ = setpoint_to_;
  gripper_.mode = GripperCommand::Mode::kOpening;
  gripper_.opening_m = info_.gripper_max_opening_m;
  if (world_->scenario().sleep_products) sleep_.emplace(*world_);
}

MujocoBackend::~MujocoBackend() = default;

Error MujocoBackend::LinkLost() const {
  if (!fault_.empty()) return MakeError(ErrorCode::kLinkLost, "simulator stopped: " + fault_);
  return MakeError(ErrorCode::kLinkLost, "link to the robot lost");
}

double MujocoBackend::Now() const { return world_->data()->time; }

Expected<JointState> MujocoBackend::ReadJointState() {
  if (link_lost_) return LinkLost();
  const mjData* d = world_->data();
  JointState s;
  s.stamp_s = d->time;
  for (size_t i = 0; i < world_->ids().arm_qpos.size(); ++i) {
    s.position_rad.push_back(d->qpos[world_->ids().arm_qpos[i]]);
    s.velocity_rad_s.push_back(d->qvel[world_->ids().arm_dof[i]]);
  }
  return s;
}

Status MujocoBackend::SendJointCommand(const JointCommand& command) {
  if (link_lost_) return LinkLost();
  const Status valid = ValidateJointCommand(info_, command, &setpoint_from_);
  if (!valid.ok()) return valid;
  setpoint_to_ = command.position_rad;
  return Status::Ok();
}

Expected<ProximityReading> MujocoBackend::ReadProximity() {
  if (link_lost_) return LinkLost();
  std::array<uint64_t, 8> words;
  for (auto& w : words) w = proximity_rng_();
  ProximityReading r = CastProximityRays(world_->model(), world_->data(), world_->ids().proximity_site,
                                         world_->scenario().proximity, words);
  for (int k = 0; k < 4; ++k) {
    const ProximityFault& f = proximity_faults_[k];
    if (f.mode == ProximityFault::Mode::kDead) {
      r.distance_m[k] = std::numeric_limits<double>::quiet_NaN();
      r.in_range[k] = false;
    } else if (f.mode == ProximityFault::Mode::kStuck) {
      r.distance_m[k] = f.stuck_m;
      r.in_range[k] = f.stuck_m < world_->scenario().proximity.max_range_m;
    }
  }
  return r;
}

Expected<GripperReading> MujocoBackend::ReadGripper() {
  if (link_lost_) return LinkLost();
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  const WorldIds& ids = world_->ids();
  GripperReading g;
  g.stamp_s = d->time;
  g.opening_m = d->qpos[ids.finger_qpos[0]] + d->qpos[ids.finger_qpos[1]];
  for (int k = 0; k < 2; ++k) g.pads[k] = ReadPad(m, d, ids.pad_geom[k], ids.pad_site[k], taxels_, pad_law_);
  return g;
}

Status MujocoBackend::SendGripperCommand(const GripperCommand& command) {
  if (link_lost_) return LinkLost();
  if (Status valid = ValidateGripperCommand(info_, command); !valid.ok()) return valid;
  gripper_ = command;
  return Status::Ok();
}

Renderer* MujocoBackend::renderer() {
  if (!gl_) return nullptr;
  if (!renderer_) renderer_ = std::make_unique<Renderer>(*gl_, *world_);
  return renderer_.get();
}

namespace {

// True when the camera model needs each pixel's surface optics: the stereo model's material holes
// with a product in the scene that is not matte.
bool NeedsSurfaces(const World& world, const DepthNoiseConfig& noise) {
  if (!noise.enabled || noise.model != DepthNoiseModel::kStereo || !noise.material_holes) return false;
  const SurfaceOptics matte;
  const std::vector<const ProductSpec*> specs = TrueProductSpecs(world);
  return std::any_of(specs.begin(), specs.end(), [&](const ProductSpec* p) {
    return p->surface.albedo != matte.albedo || p->surface.specular != matte.specular;
  });
}

// Each pixel's surface optics from the product it sees (fixtures keep the matte default).
SurfaceMap SurfacesSeen(const World& world, const SegmentationImage& segmentation) {
  const std::vector<const ProductSpec*> specs = TrueProductSpecs(world);
  const SurfaceOptics matte;
  const std::vector<int> instance = InstanceLabels(world, segmentation);
  SurfaceMap map;
  map.albedo.assign(instance.size(), static_cast<float>(matte.albedo));
  map.specular.assign(instance.size(), static_cast<float>(matte.specular));
  for (size_t i = 0; i < instance.size(); ++i)
    if (instance[i] >= 0) {
      map.albedo[i] = static_cast<float>(specs[instance[i]]->surface.albedo);
      map.specular[i] = static_cast<float>(specs[instance[i]]->surface.specular);
    }
  return map;
}

}  // namespace

Expected<DepthFrame> MujocoBackend::CaptureDepth(const std::string& camera) {
  if (link_lost_) return LinkLost();
  const auto& cams = world_->scenario().cameras;
  const auto it = std::find_if(cams.begin(), cams.end(), [&](const CameraConfig& c) { return c.name == camera; });
  if (it == cams.end()) {
    std::string known;
    for (const auto& c : cams) known += (known.empty() ? "" : ", ") + c.name;
    return MakeError(ErrorCode::kNotFound, "no camera named '" + camera + "' (cameras: " + known + ")");
  }
  Renderer* r = renderer();
  if (!r) return MakeError(ErrorCode::kUnavailable, "this backend was built without a GL context");
  DepthFrame frame;
  frame.stamp_s = Now();
  frame.camera = camera;
  const int index = static_cast<int>(it - cams.begin());
  SurfaceMap surfaces;
  if (NeedsSurfaces(*world_, it->noise)) {
    SegmentationImage segmentation;
    frame.image = r->RenderDepth(index, &segmentation);
    surfaces = SurfacesSeen(*world_, segmentation);
  } else {
    frame.image = r->RenderDepth(index);
  }
  depth_model_.Apply(frame.image, it->noise, depth_rng_(), surfaces);
  if (auto d = dropouts_.find(camera); d != dropouts_.end()) DropRegions(frame.image, d->second, depth_rng_);
  return frame;
}

void MujocoBackend::InjectLinkLoss() {
  link_lost_ = true;
  setpoint_from_ = setpoint_to_;
}

void MujocoBackend::RunDisconnected(double seconds) {
  if (!link_lost_ || !fault_.empty()) return;  // a diverged simulation is not stepped further
  setpoint_from_ = setpoint_to_;
  const int steps = static_cast<int>(std::lround(seconds / world_->model()->opt.timestep));
  for (int s = 0; s < steps && fault_.empty(); ++s) StepPhysics(1.0);
}

void MujocoBackend::SetProximityFault(int sensor, const ProximityFault& fault) {
  if (sensor < 0 || sensor >= 4 || !std::isfinite(fault.stuck_m))
    ThrowInvalid("proximity fault: sensor " + std::to_string(sensor) + " is not 0..3, or the stuck value is not finite");
  proximity_faults_[sensor] = fault;
}

void MujocoBackend::SetDepthDropout(const std::string& camera, const DepthDropout& dropout) {
  if (dropout.regions < 0 || dropout.size_px < 0) ThrowInvalid("depth dropout: negative region count or size");
  dropouts_[camera] = dropout;
}

void MujocoBackend::KnockCamera(int index, const Pose& X_delta) {
  const mjModel* m = world_->model();
  mjData* d = world_->data();
  if (index < 0 || index >= static_cast<int>(world_->ids().camera_mount.size()) || !X_delta.matrix().allFinite())
    ThrowInvalid("camera knock: no camera " + std::to_string(index) + ", or a non-finite move");
  const int k = world_->ids().camera_mount[index];
  // The mount's frame is MuJoCo's camera frame: optical x, -y, -z.
  Pose F = Pose::Identity();
  F.linear() = Vec3(1, -1, -1).asDiagonal();
  Pose X_BM = Pose::Identity();
  const Eigen::Quaterniond q(d->mocap_quat[4 * k], d->mocap_quat[4 * k + 1], d->mocap_quat[4 * k + 2], d->mocap_quat[4 * k + 3]);
  X_BM.linear() = q.toRotationMatrix();
  X_BM.translation() = Vec3(d->mocap_pos[3 * k], d->mocap_pos[3 * k + 1], d->mocap_pos[3 * k + 2]);
  X_BM = X_BM * F.inverse() * X_delta * F;
  const Eigen::Quaterniond q_new(X_BM.linear());
  const double wxyz[4] = {q_new.w(), q_new.x(), q_new.y(), q_new.z()};
  for (int i = 0; i < 4; ++i) d->mocap_quat[4 * k + i] = wxyz[i];
  for (int i = 0; i < 3; ++i) d->mocap_pos[3 * k + i] = X_BM.translation()[i];
  // Only the derived frames: the dynamics' state is untouched.
  mj_kinematics(m, d);
  mj_camlight(m, d);
}

void MujocoBackend::Pull(int body, const Vec3& force_B, double seconds) {
  if (body <= 0 || body >= world_->model()->nbody || !force_B.allFinite() || !(seconds >= 0))
    ThrowInvalid("pull: body " + std::to_string(body) + ", a non-finite force or a negative duration");
  if (sleep_) sleep_->Wake(body);
  pull_body_ = body;
  pull_force_ = force_B;
  pull_until_s_ = Now() + seconds;
}

void MujocoBackend::StepPhysics(double alpha) {
  const mjModel* m = world_->model();
  mjData* d = world_->data();
  const WorldIds& ids = world_->ids();
  const double period = info_.command_period_s;
  for (size_t i = 0; i < ids.arm_actuator.size(); ++i) {
    const int a = ids.arm_actuator[i];
    // Feed-forward as an industrial controller does: the set-point velocity through the servo's
    // damping (biasprm[2] = -kv), so a ramp is tracked without lag, inside the servo law and so
    // within its torque limit: tau = clamp(kp (q_d - q) + kv (v_d - qdot)). (Applied outside the
    // clamp it could exceed the limit and the joint ran away: T at 1.2 rad/s with 20 N m.)
    const double kp = m->actuator_gainprm[mjNGAIN * a], kv = -m->actuator_biasprm[mjNBIAS * a + 2];
    const double v_des = (setpoint_to_[i] - setpoint_from_[i]) / period;
    d->ctrl[a] = setpoint_from_[i] + alpha * (setpoint_to_[i] - setpoint_from_[i]) + kv / kp * v_des;
    // And gravity and Coriolis compensation.
    d->qfrc_applied[ids.arm_dof[i]] = d->qfrc_bias[ids.arm_dof[i]];
  }
  for (int k = 0; k < 2; ++k) {
    const double q = d->qpos[ids.finger_qpos[k]], qd = d->qvel[ids.finger_dof[k]];
    double f = 0;
    if (gripper_.mode == GripperCommand::Mode::kForce) {
      f = -gripper_.force_n;  // the joint coordinate opens; squeezing pushes it down
    } else {
      f = kFingerKp * (0.5 * gripper_.opening_m - q) - kFingerKd * qd;
    }
    // Cancel the finger's own gravity load so the commanded force is what the pad applies.
    d->ctrl[ids.finger_actuator[k]] = std::clamp(f + d->qfrc_bias[ids.finger_dof[k]],
                                                 -kFingerMaxForce, kFingerMaxForce);
  }
  // The pads' torsional friction for this step from their normal force after the last one.
  for (int k = 0; k < 2; ++k)
    world_->SetTorsionalFriction(ids.pad_geom[k], PadTorsionalFriction(m, d, ids.pad_geom[k], pad_law_));
  if (pull_body_ >= 0) {
    const bool on = d->time < pull_until_s_;
    for (int i = 0; i < 3; ++i) d->xfrc_applied[6 * pull_body_ + i] = on ? pull_force_[i] : 0.0;
    if (!on) pull_body_ = -1;
  }
  if (sleep_) sleep_->BeforeStep();
  mj_step(m, d);
  // A diverged step, or contacts dropped for lack of room, would be silent garbage: stop here.
  if (d->warning[mjWARN_BADQACC].number > 0) fault_ = "simulation diverged (MuJoCo reported bad accelerations)";
  if (d->warning[mjWARN_CONTACTFULL].number > 0) fault_ = "contact buffer full (nconmax): contacts were dropped";
  if (d->warning[mjWARN_CNSTRFULL].number > 0) fault_ = "constraint buffer full (njmax): constraints were dropped";
  if (!fault_.empty()) link_lost_ = true;
}

Expected<double> MujocoBackend::WaitForNextCycle() {
  if (link_lost_) return LinkLost();
  const int steps = static_cast<int>(std::lround(info_.command_period_s / world_->model()->opt.timestep));
  for (int s = 1; s <= steps && !link_lost_; ++s) StepPhysics(static_cast<double>(s) / steps);
  if (link_lost_) return LinkLost();
  setpoint_from_ = setpoint_to_;
  return Now();
}

}  // namespace restock
