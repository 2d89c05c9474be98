#include "sim/world/chain_from_mjcf.h"

#include <algorithm>
#include <limits>
#include <memory>

namespace restock {
namespace {

Pose BodyInParent(const mjModel* m, int b) { return PoseFromPosQuat(m->body_pos + 3 * b, m->body_quat + 4 * b); }

Pose Translation(const Vec3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

// A named frame: the body it is fixed to and its pose in that body; -1 when unknown.
int FrameBody(const mjModel* m, const std::string& name, Pose& X_body_frame) {
  const int site = mj_name2id(m, mjOBJ_SITE, name.c_str());
  if (site >= 0) {
    X_body_frame = PoseFromPosQuat(m->site_pos + 3 * site, m->site_quat + 4 * site);
    return m->site_bodyid[site];
  }
  X_body_frame = Pose::Identity();
  return mj_name2id(m, mjOBJ_BODY, name.c_str());
}

}  // namespace

Expected<SerialChain> ChainFromModel(const mjModel* m, const std::string& base, const std::vector<std::string>& frames) {
  if (frames.empty()) return MakeError(ErrorCode::kInvalidArgument, "kinematic chain: no frame named");
  const int base_body = mj_name2id(m, mjOBJ_BODY, base.c_str());
  if (base_body < 0) return MakeError(ErrorCode::kNotFound, "kinematic chain: no body '" + base + "'");
  Pose X_tip_frame;
  const int tip = FrameBody(m, frames[0], X_tip_frame);
  if (tip < 0) return MakeError(ErrorCode::kNotFound, "kinematic chain: no site or body '" + frames[0] + "'");
  // Bodies from the base's child down to the tip.
  std::vector<int> path;
  for (int b = tip; b != base_body; b = m->body_parentid[b]) {
    if (b == 0) return MakeError(ErrorCode::kInvalidArgument, "kinematic chain: '" + frames[0] +
                                                                  "' does not hang below body '" + base + "'");
    path.push_back(b);
  }
  std::reverse(path.begin(), path.end());

  SerialChain chain;
  chain.base = base;
  // For every body on the path: the index of the last joint at or above it, and its pose in
  // that joint's moving frame.
  std::vector<int> joint_of(m->nbody, -2);
  std::vector<Pose> X_joint_body(m->nbody, Pose::Identity());
  joint_of[base_body] = -1;
  Pose pending = Pose::Identity();  // base or last joint's moving frame -> current body
  int last = -1;
  for (int b : path) {
    pending = pending * BodyInParent(m, b);
    if (m->body_jntnum[b] > 1)
      return MakeError(ErrorCode::kInvalidArgument, std::string("kinematic chain: body '") +
                                                        mj_id2name(m, mjOBJ_BODY, b) + "' has more than one joint");
    if (m->body_jntnum[b] == 1) {
      const int j = m->body_jntadr[b];
      const int type = m->jnt_type[j];
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
        return MakeError(ErrorCode::kInvalidArgument, std::string("kinematic chain: joint '") +
                                                          mj_id2name(m, mjOBJ_JOINT, j) + "' is neither hinge nor slide");
      ChainJoint cj;
      cj.name = mj_id2name(m, mjOBJ_JOINT, j) ? mj_id2name(m, mjOBJ_JOINT, j) : "joint" + std::to_string(j);
      cj.type = type == mjJNT_HINGE ? ChainJoint::Type::kRevolute : ChainJoint::Type::kPrismatic;
      const Vec3 anchor(m->jnt_pos[3 * j], m->jnt_pos[3 * j + 1], m->jnt_pos[3 * j + 2]);
      cj.X_PJ = pending * Translation(anchor);
      cj.axis_J = Vec3(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2]).normalized();
      const double inf = std::numeric_limits<double>::infinity();
      cj.lower = m->jnt_limited[j] ? m->jnt_range[2 * j] : -inf;
      cj.upper = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : inf;
      chain.joints.push_back(cj);
      last = chain.dof() - 1;
      pending = Translation(-anchor);  // the body frame seen from the joint's moving frame
    }
    joint_of[b] = last;
    X_joint_body[b] = pending;
  }
  const int vel = mj_name2id(m, mjOBJ_NUMERIC, "max_velocity");
  if (vel >= 0)
    for (int i = 0; i < chain.dof() && i < m->numeric_size[vel]; ++i)
      chain.joints[i].max_velocity = m->numeric_data[m->numeric_adr[vel] + i];
  for (const auto& name : frames) {
    Pose X_body_frame;
    const int b = FrameBody(m, name, X_body_frame);
    if (b < 0) return MakeError(ErrorCode::kNotFound, "kinematic chain: no site or body '" + name + "'");
    if (joint_of[b] == -2)
      return MakeError(ErrorCode::kInvalidArgument, "kinematic chain: frame '" + name + "' is not on the chain from '" +
                                                        base + "' to '" + frames[0] + "'");
    chain.frames.push_back({name, joint_of[b], X_joint_body[b] * X_body_frame});
  }
  return chain;
}

namespace {

Pose WorldPose(const mjtNum* pos, const mjtNum* mat) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

}  // namespace

bool IsCollisionGeom(const mjModel* m, int g) { return m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0; }

bool IsInSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

Expected<CollisionShape> GeomShape(const mjModel* m, const mjData* d, int g) {
  const char* gname = mj_id2name(m, mjOBJ_GEOM, g);
  CollisionShape s;
  s.name = gname ? gname : std::string(mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g])) + "_geom" + std::to_string(g);
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX: s.type = CollisionShape::Type::kBox; s.size = 2 * Vec3(size[0], size[1], size[2]); break;
    case mjGEOM_SPHERE: s.type = CollisionShape::Type::kSphere; s.size = Vec3(size[0], 0, 0); break;
    case mjGEOM_CAPSULE: s.type = CollisionShape::Type::kCapsule; s.size = Vec3(size[0], 2 * size[1], 0); break;
    case mjGEOM_CYLINDER: s.type = CollisionShape::Type::kCylinder; s.size = Vec3(size[0], 2 * size[1], 0); break;
    default:
      return MakeError(ErrorCode::kInvalidArgument, "geom '" + s.name + "' is not a box, sphere, capsule or cylinder");
  }
  s.X_FS = WorldPose(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g);
  return s;
}

Expected<RobotGeometry> RobotGeometryFromModel(const mjModel* m, const mjData* d, const SerialChain& chain,
                                               const VecX& q) {
  const int base = mj_name2id(m, mjOBJ_BODY, chain.base.c_str());
  if (base < 0) return MakeError(ErrorCode::kNotFound, "robot geometry: no body '" + chain.base + "'");
  if (q.size() != chain.dof()) return MakeError(ErrorCode::kInvalidArgument, "robot geometry: q has the wrong size");
  const Pose X_WB = WorldPose(d->xpos + 3 * base, d->xmat + 9 * base);
  const std::vector<Pose> X_BJ = JointPoses(chain, q);
  // The chain joint a body moves with: its own or its nearest ancestor's; -1 for the base itself;
  // -2 when it is not below the base at all.
  auto chain_joint_of = [&](int b) {
    for (; b != 0; b = m->body_parentid[b]) {
      if (b == base) return -1;
      for (int k = 0; k < m->body_jntnum[b]; ++k) {
        const char* name = mj_id2name(m, mjOBJ_JOINT, m->body_jntadr[b] + k);
        for (int i = 0; i < chain.dof(); ++i)
          if (name && chain.joints[i].name == name) return i;
      }
    }
    return -2;
  };
  RobotGeometry g;
  for (int i = 0; i < m->ngeom; ++i) {
    if (!IsCollisionGeom(m, i)) continue;
    const int joint = chain_joint_of(m->geom_bodyid[i]);
    if (joint == -2) continue;
    auto shape = GeomShape(m, d, i);
    if (!shape.ok()) return MakeError(shape.error().code, "robot geometry: " + shape.error().message);
    CollisionShape s = shape.value();
    const Pose X_BG = X_WB.inverse() * s.X_FS;
    s.X_FS = joint < 0 ? X_BG : X_BJ[joint].inverse() * X_BG;
    g.shapes.push_back({joint, s});
  }
  return g;
}

Expected<SerialChain> LoadChainFromMjcf(const std::string& path, const std::string& base,
                                        const std::vector<std::string>& frames) {
  char error[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)),
                                                 mj_deleteModel);
  if (!m) return MakeError(ErrorCode::kParseError, path + ": " + error);
  auto chain = ChainFromModel(m.get(), base, frames);
  if (!chain.ok()) return MakeError(chain.error().code, path + ": " + chain.error().message);
  return chain;
}

}  // namespace restock
