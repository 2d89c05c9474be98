// Kinematics of a serial arm (paper, sections 3.3 and 4): forward kinematics and geometric
// Jacobians to any frame fixed on the chain (the flange, the TCP, each proximity sensor).
// The chain is plain data; sim/world/chain_from_mjcf.* reads it from the same MJCF the simulator
// loads, so the planner's model and the simulated robot cannot drift apart. Nothing here is
// specific to one arm.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/pose.h"

namespace restock {

using VecX = Eigen::VectorXd;
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows: linear (3), then angular (3)

/// One joint of the chain. Its frame J sits at X_PJ in the previous joint's moving frame P (the
/// chain base for the first joint) when every joint is at zero; it moves about or along `axis_J`.
struct ChainJoint {
  enum class Type { kRevolute, kPrismatic };
  std::string name;
  Type type = Type::kRevolute;
  Pose X_PJ = Pose::Identity();
  Vec3 axis_J = Vec3::UnitZ();  // unit
  double lower = 0, upper = 0;  // rad or m
  double max_velocity = 0;      // rad/s or m/s; 0 when the description gives none
};

/// A frame F rigidly attached after joint `joint` (-1: the chain base) at X_JF.
struct ChainFrame {
  std::string name;
  int joint = -1;
  Pose X_JF = Pose::Identity();
};

/// A serial chain from a base frame B through its joints, with named frames on its links.
struct SerialChain {
  std::string base;               // the base body's name in the description
  std::vector<ChainJoint> joints;
  std::vector<ChainFrame> frames;

  int dof() const { return static_cast<int>(joints.size()); }
  /// Index of the frame named `name`; an error listing the known frames otherwise.
  Expected<int> FrameIndex(const std::string& name) const;
  /// Joint positions clamped into the limits.
  VecX Clamp(const VecX& q) const;
  /// True when every q lies within its joint's limits (with `tolerance`).
  bool WithinLimits(const VecX& q, double tolerance = 0) const;
};

/// Every joint's moving frame in the base frame at q (size dof).
std::vector<Pose> JointPoses(const SerialChain& chain, const VecX& q);

/// Pose X_BF of frame `frame` at q. Precondition (checked, throws RestockError): q has dof finite
/// entries and the frame index is valid.
Pose ForwardKinematics(const SerialChain& chain, const VecX& q, int frame);

/// Geometric Jacobian of frame `frame` at q, at the frame's origin, expressed in the base frame:
/// [v; w] = J qdot. Same preconditions as ForwardKinematics.
Jacobian6 FrameJacobian(const SerialChain& chain, const VecX& q, int frame);

}  // namespace restock
