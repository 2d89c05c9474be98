// The planner's collision world (paper, section 3.3): the arm's links and gripper as FCL shapes
// posed by the kinematics, the static fixtures (shelf, tray table), an OctoMap built from the
// workspace camera's cloud with the robot's own points removed, and the product the gripper
// carries. Yes/no checks and clearance (distance) queries. FCL and OctoMap stay in the source.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/control/held_load.h"
#include "core/kinematics/serial_chain.h"

namespace restock {

/// A primitive shape S posed in a frame F (a link, the base, or a chain frame).
struct CollisionShape {
  enum class Type { kBox, kSphere, kCapsule, kCylinder };
  Type type = Type::kBox;
  Vec3 size = Vec3::Zero();  // box: full extents; sphere: radius in x; capsule, cylinder: radius in
                             // x and full length of the axis (S's z) in y
  Pose X_FS = Pose::Identity();
  std::string name;
};

/// The arm's collision geometry: each shape fixed after joint `joint` (-1: the base).
struct RobotGeometry {
  struct LinkShape {
    int joint = -1;
    CollisionShape shape;
  };
  std::vector<LinkShape> shapes;
  int self_exclusion = 3;  // links up to this many joints apart are not checked against each other
};

/// What a query found: the pair involved (names) and, for clearance, their distance.
struct CollisionReport {
  bool colliding = false;
  double clearance_m = 0;  // Check: 0 when colliding; Clearance: min signed distance (negative:
                           // the deepest penetration)
  std::string robot_part, other;
  Vec3 where_B = Vec3::Zero();  // Check: a contact point of the colliding pair (base frame)
};

/// Points one depth sensor saw, and where it saw them from (base frame).
struct SensorScan {
  std::vector<Vec3> points_B;
  Vec3 sensor_B = Vec3::Zero();
};

class CollisionWorld {
 public:
  CollisionWorld(SerialChain chain, RobotGeometry robot);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  const SerialChain& chain() const;

  /// A static obstacle posed in the base frame.
  void AddFixture(const CollisionShape& shape_B);
  /// Removes every fixture named `name`; returns how many there were.
  int RemoveFixture(const std::string& name);

  /// Replaces the OctoMap by one built from every scan (rays from each scan's sensor, resolution
  /// in m), leaving out the robot's own image at q_robot (points within `robot_padding_m` of it,
  /// or that many of it once moved up to `robot_depth_padding_m` farther along their ray: depth
  /// noise brings a surface's points nearer the sensor) and points within `fixture_padding_m` of
  /// a fixture (modelled exactly already; its noisy image would stand proud of it). Errors:
  /// non-positive resolution, negative padding, NaN sensor, wrong q size. Returns the points kept.
  Expected<size_t> SetOctomap(const std::vector<SensorScan>& scans, double resolution_m, const VecX& q_robot,
                              double robot_padding_m, double fixture_padding_m = 0,
                              double robot_depth_padding_m = 0);
  /// The same from one sensor.
  Expected<size_t> SetOctomap(const std::vector<Vec3>& points_B, const Vec3& sensor_B, double resolution_m,
                              const VecX& q_robot, double robot_padding_m, double fixture_padding_m = 0,
                              double robot_depth_padding_m = 0) {
    return SetOctomap({SensorScan{points_B, sensor_B}}, resolution_m, q_robot, robot_padding_m, fixture_padding_m,
                      robot_depth_padding_m);
  }

  /// Attaches a carried object to chain frame `frame` (checked with the robot's parts, but not
  /// against the links it touches: the last `self_exclusion` links); Detach removes it. `load`,
  /// in that frame's coordinates, is what it asks of the grasp, for the planners' hold bound
  /// (PathValidity::carried_hold_n); without one only its shape counts.
  void Attach(const CollisionShape& shape_in_frame, int frame, std::optional<HeldLoad> load = std::nullopt);
  void Detach();
  /// The attached object's pose X_BS at q, or none when nothing is attached.
  std::optional<Pose> CarriedPose(const VecX& q) const;
  /// The pose X_BF at q of the frame the object is attached to, or none when nothing is.
  std::optional<Pose> CarriedFramePose(const VecX& q) const;
  /// The attached object's load, or none.
  const std::optional<HeldLoad>& CarriedLoad() const;

  /// Whether the arm at q collides with a fixture, the OctoMap, the carried object's surroundings,
  /// or itself (links more than self_exclusion apart). Precondition: q of chain().dof() values.
  CollisionReport Check(const VecX& q) const;
  /// The same with the minimum signed clearance over every checked pair (slower): the distance
  /// when free, minus the deepest penetration depth when colliding.
  CollisionReport Clearance(const VecX& q) const;
  /// The same, but pairs whose bounding boxes lie farther apart than `cap_m` are skipped and the
  /// result is at most cap_m: what a planner's clearance cost needs, much faster.
  CollisionReport Clearance(const VecX& q, double cap_m) const;
  /// The minimum signed clearance between the fixtures and the robot's parts on the joints before
  /// `first_free_joint` (the arm short of its hand: the hand must come near what it takes and
  /// places), at most cap_m; the OctoMap and the carried object do not count. Precondition as Check.
  CollisionReport FixtureClearance(const VecX& q, int first_free_joint, double cap_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace restock
