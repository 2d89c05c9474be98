#include "core/kinematics/serial_chain.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace restock {
namespace {

void CheckArguments(const SerialChain& chain, const VecX& q, int frame) {
  if (q.size() != chain.dof())
    throw RestockError(MakeError(ErrorCode::kInvalidArgument, "kinematics: " + std::to_string(q.size()) +
                                                                  " joint values for a chain of " +
                                                                  std::to_string(chain.dof()) + " joints"));
  if (!q.allFinite())
    throw RestockError(MakeError(ErrorCode::kInvalidArgument, "kinematics: a joint value is not finite"));
  if (frame < 0 || frame >= static_cast<int>(chain.frames.size()))
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
                                 "kinematics: frame index " + std::to_string(frame) + " of " +
                                     std::to_string(chain.frames.size())));
}

// The motion of one joint at position x, in its own frame.
Pose JointMotion(const ChainJoint& j, double x) {
  Pose M = Pose::Identity();
  if (j.type == ChainJoint::Type::kRevolute) M.linear() = Eigen::AngleAxisd(x, j.axis_J).toRotationMatrix();
  else M.translation() = x * j.axis_J;
  return M;
}

}  // namespace

Expected<int> SerialChain::FrameIndex(const std::string& name) const {
  std::string known;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == name) return static_cast<int>(i);
    known += (known.empty() ? "" : ", ") + frames[i].name;
  }
  return MakeError(ErrorCode::kNotFound, "kinematics: no frame '" + name + "' on the chain (" + known + ")");
}

VecX SerialChain::Clamp(const VecX& q) const {
  VecX out = q;
  for (int i = 0; i < dof() && i < q.size(); ++i) out[i] = std::clamp(q[i], joints[i].lower, joints[i].upper);
  return out;
}

bool SerialChain::WithinLimits(const VecX& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i)
    if (!(q[i] >= joints[i].lower - tolerance && q[i] <= joints[i].upper + tolerance)) return false;
  return true;
}

std::vector<Pose> JointPoses(const SerialChain& chain, const VecX& q) {
  std::vector<Pose> X_BJ(chain.joints.size());
  Pose X = Pose::Identity();
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    X = X * chain.joints[i].X_PJ * JointMotion(chain.joints[i], q[static_cast<int>(i)]);
    X_BJ[i] = X;
  }
  return X_BJ;
}

Pose ForwardKinematics(const SerialChain& chain, const VecX& q, int frame) {
  CheckArguments(chain, q, frame);
  const ChainFrame& f = chain.frames[frame];
  if (f.joint < 0) return f.X_JF;
  // Only the joints up to the frame's link matter.
  Pose X = Pose::Identity();
  for (int i = 0; i <= f.joint; ++i) X = X * chain.joints[i].X_PJ * JointMotion(chain.joints[i], q[i]);
  return X * f.X_JF;
}

Jacobian6 FrameJacobian(const SerialChain& chain, const VecX& q, int frame) {
  CheckArguments(chain, q, frame);
  Jacobian6 J = Jacobian6::Zero(6, chain.dof());
  const ChainFrame& f = chain.frames[frame];
  if (f.joint < 0) return J;
  const std::vector<Pose> X_BJ = JointPoses(chain, q);
  const Vec3 p_BF = (X_BJ[f.joint] * f.X_JF).translation();
  for (int i = 0; i <= f.joint; ++i) {
    // The joint's axis does not move with its own motion, so the moving frame gives it.
    const Vec3 axis_B = X_BJ[i].linear() * chain.joints[i].axis_J;
    if (chain.joints[i].type == ChainJoint::Type::kRevolute) {
      J.col(i).head<3>() = axis_B.cross(p_BF - X_BJ[i].translation());
      J.col(i).tail<3>() = axis_B;
    } else {
      J.col(i).head<3>() = axis_B;
    }
  }
  return J;
}

}  // namespace restock
