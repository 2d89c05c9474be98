// The arm's kinematic chain read from its MJCF through MuJoCo's own compiler (defaults, degrees,
// includes and orientations exactly as the simulator reads them), handed to core/ as plain data.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/kinematics/serial_chain.h"
#include "core/planning/collision_world.h"

namespace restock {

/// The chain from body `base` to the body that holds `frames[0]`, with every named frame (a site
/// or a body) that lies on it. Hinge joints become revolute, slide joints prismatic; a ball or
/// free joint on the path, a frame off the path or an unknown name is an error naming it. Speed
/// limits come from the model's numeric `max_velocity`, in chain order, when it has one.
Expected<SerialChain> ChainFromModel(const mjModel* model, const std::string& base,
                                     const std::vector<std::string>& frames);

/// The same from an MJCF file; errors name the file.
Expected<SerialChain> LoadChainFromMjcf(const std::string& path, const std::string& base,
                                        const std::vector<std::string>& frames);

/// True for a geom the physics collides (contype or conaffinity set), false for visual-only ones.
bool IsCollisionGeom(const mjModel* model, int geom);

/// True if `body` is `root` or hangs below it in the model's tree (the robot: root = its base).
bool IsInSubtree(const mjModel* model, int body, int root);

/// Geom `geom` as a collision shape posed in MuJoCo's world frame (from `data`), named after the
/// geom or, unnamed, "<body>_geom<index>"; an error naming it unless box, sphere, capsule or cylinder.
Expected<CollisionShape> GeomShape(const mjModel* model, const mjData* data, int geom);

/// The collision geometry of the chain's links and of everything rigidly below its tip (the
/// gripper, its fingers where `data` has them now), each shape fixed after its nearest chain
/// joint. `data` must hold forward kinematics of the model (mj_kinematics) with the chain at
/// `q`. Visual-only geoms (contype = conaffinity = 0) are left out; a collision geom that is not
/// a box, sphere, capsule or cylinder is an error naming it.
Expected<RobotGeometry> RobotGeometryFromModel(const mjModel* model, const mjData* data, const SerialChain& chain,
                                               const VecX& q);

}  // namespace restock
