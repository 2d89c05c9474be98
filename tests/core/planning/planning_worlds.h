// Small planning worlds shared by the planner tests.
#pragma once

#include <Eigen/Geometry>

#include "core/planning/collision_world.h"

namespace restock::testing {

// A two-link arm: yaw about z at the origin, then the forearm's pitch about y at x = 0.3; both
// links 2 cm capsules 0.3 m long; a 3 cm ball at (0.57, 0, 0), where the forearm passes on the
// straight joint path from kForearmStart to kForearmGoal.
inline CollisionWorld ForearmOverBallWorld() {
  SerialChain c;
  c.base = "base";
  for (int i = 0; i < 2; ++i) {
    ChainJoint j;
    j.name = "j" + std::to_string(i);
    j.X_PJ.translation() = Vec3(i == 0 ? 0.0 : 0.3, 0, 0);
    j.axis_J = i == 0 ? Vec3::UnitZ() : Vec3::UnitY();
    j.lower = -3;
    j.upper = 3;
    c.joints.push_back(j);
  }
  RobotGeometry g;
  for (int i = 0; i < 2; ++i) {
    CollisionShape s;
    s.type = CollisionShape::Type::kCapsule;
    s.size = Vec3(0.02, 0.3, 0);
    s.X_FS.translation() = Vec3(0.15, 0, 0);
    s.X_FS.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
    s.name = "link" + std::to_string(i);
    g.shapes.push_back({i, s});
  }
  CollisionWorld world(c, g);
  CollisionShape ball;
  ball.type = CollisionShape::Type::kSphere;
  ball.size = Vec3(0.03, 0, 0);
  ball.X_FS.translation() = Vec3(0.57, 0.0, 0);
  ball.name = "ball";
  world.AddFixture(ball);
  return world;
}

inline const VecX kForearmStart = Eigen::Vector2d(-0.8, 0.0);
inline const VecX kForearmGoal = Eigen::Vector2d(0.8, 0.0);

// Start, goal and joint limits of the forearm problem, for any planner's problem struct.
template <typename Problem>
void SetForearmEnds(Problem& p, const CollisionWorld& world) {
  p.start = kForearmStart;
  p.goal = kForearmGoal;
  p.lower = world.chain().Clamp(VecX::Constant(2, -10));
  p.upper = world.chain().Clamp(VecX::Constant(2, 10));
}

}  // namespace restock::testing
