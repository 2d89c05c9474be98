// Rigid transforms and points with frames in their names: X_BC is the pose of frame C in frame B,
// p_BQ is point Q expressed in B. World W is the floor origin, base B the robot base, C a camera.
#pragma once

#include <Eigen/Geometry>
#include <array>

namespace restock {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

/// Row-major 4x4 copy of a pose, the layout our JSON files use.
std::array<double, 16> ToRowMajor(const Pose& X);

/// Pose from a translation and a rotation about world z (yaw), the only free rotation of an
/// upright product.
Pose PoseFromXyzYaw(const Vec3& p, double yaw);

/// Pose from a position and a quaternion (w, x, y, z), MuJoCo's order.
Pose PoseFromPosQuat(const double pos[3], const double quat_wxyz[4]);

/// Camera pose that sits at p_WC and looks at p_WT with image "up" as close to world +z as
/// possible. Camera convention is the optical one: +z forward, +x right, +y down.
Pose LookAt(const Vec3& p_WC, const Vec3& p_WT);

}  // namespace restock
