// FCL and OctoMap translation unit for the planner's collision world.
#include "core/planning/collision_world.h"

#include <fcl/fcl.h>
#include <octomap/octomap.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace restock {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry MakeGeometry(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kBox: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case CollisionShape::Type::kSphere: return std::make_shared<fcl::Sphered>(s.size.x());
    case CollisionShape::Type::kCapsule: return std::make_shared<fcl::Capsuled>(s.size.x(), s.size.y());
    case CollisionShape::Type::kCylinder: return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
  }
  return nullptr;
}

// True when p (base frame) lies within `pad` of the shape posed at X_BS: the robot's own image.
bool NearShape(const CollisionShape& s, const Pose& X_BS, const Vec3& p_B, double pad) {
  const Vec3 p = X_BS.inverse() * p_B;
  switch (s.type) {
    case CollisionShape::Type::kBox: return ((p.cwiseAbs() - s.size / 2).array() <= pad).all();
    case CollisionShape::Type::kSphere: return p.norm() <= s.size.x() + pad;
    case CollisionShape::Type::kCapsule: {
      const double z = std::clamp(p.z(), -s.size.y() / 2, s.size.y() / 2);
      return (p - Vec3(0, 0, z)).norm() <= s.size.x() + pad;
    }
    case CollisionShape::Type::kCylinder:
      return std::fabs(p.z()) <= s.size.y() / 2 + pad && p.head<2>().norm() <= s.size.x() + pad;
  }
  return false;
}

// The radius of a sphere about the shape's origin that holds the whole shape.
double BoundingRadius(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kBox: return s.size.norm() / 2;
    case CollisionShape::Type::kSphere: return s.size.x();
    case CollisionShape::Type::kCapsule: return s.size.x() + s.size.y() / 2;
    case CollisionShape::Type::kCylinder: return std::hypot(s.size.x(), s.size.y() / 2);
  }
  return 0;
}

// Distance from c to the segment from a to b.
double SegmentDistance(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

// Distance between two objects, or minus the deepest penetration when they overlap, so a
// planner can tell deeper from shallower (FCL answers -1 for touching shapes it does not call
// colliding: contact, 0).
double SignedDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, bool* colliding) {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  double d = fcl::distance(&a, &b, request, result);
  if (d > 0) return d;
  fcl::CollisionRequestd contact_request(16, true);
  fcl::CollisionResultd contacts;
  d = 0;
  if (fcl::collide(&a, &b, contact_request, contacts) > 0) {
    *colliding = true;
    for (size_t k = 0; k < contacts.numContacts(); ++k) d = std::min(d, -contacts.getContact(k).penetration_depth);
  }
  return d;
}

// Broadphase callbacks over the map's voxels: the first collision (with a contact point), and
// the least signed distance below a cap (returned through `dist`, which prunes the traversal).
struct VoxelCollision {
  bool colliding = false;
  Vec3 where = Vec3::Zero();
};
bool VoxelCollisionCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* hit = static_cast<VoxelCollision*>(data);
  fcl::CollisionRequestd request(1, true);
  fcl::CollisionResultd result;
  if (fcl::collide(a, b, request, result) > 0) {
    hit->colliding = true;
    hit->where = result.getContact(0).pos;
  }
  return hit->colliding;  // true stops the traversal
}
struct VoxelDistance {
  double best;
  bool colliding = false;
};
bool VoxelDistanceCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
  auto* near = static_cast<VoxelDistance*>(data);
  near->best = std::min(near->best, SignedDistance(*a, *b, &near->colliding));
  dist = near->best;
  return false;
}

struct Part {
  std::string name;
  int joint = -1;  // -1: the base
  CollisionShape shape;
  Geometry geometry;
};

}  // namespace

struct CollisionWorld::Impl {
  SerialChain chain;
  RobotGeometry robot;
  std::vector<Part> parts;
  std::vector<std::pair<CollisionShape, std::unique_ptr<fcl::CollisionObjectd>>> fixtures;
  // The OctoMap's occupied leaves as boxes in an FCL broadphase tree, so distance queries prune
  // by bounding boxes and stop at a cap (FCL's own shape-octree distance visits far too many
  // cells for a planner's cost function).
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> voxels;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> voxel_tree;
  std::optional<Part> attached;  // its shape posed in its joint's frame
  int attached_frame = -1;       // the chain frame it is attached to
  std::optional<HeldLoad> attached_load;

  // Pose of a part at the joint poses X_BJ.
  static Pose PoseOf(const Part& p, const std::vector<Pose>& X_BJ) {
    return p.joint < 0 ? p.shape.X_FS : X_BJ[p.joint] * p.shape.X_FS;
  }

  // Every robot-side object with its name and joint, posed at q.
  struct Posed {
    const Part* part;
    fcl::CollisionObjectd object;
  };
  std::vector<Posed> PoseAll(const VecX& q) const {
    const std::vector<restock::Pose> X_BJ = JointPoses(chain, q);
    std::vector<Posed> out;
    out.reserve(parts.size() + 1);
    auto add = [&](const Part& p) {
      out.push_back({&p, fcl::CollisionObjectd(p.geometry, fcl::Transform3d(PoseOf(p, X_BJ)))});
      out.back().object.computeAABB();
    };
    for (const auto& p : parts) add(p);
    if (attached) add(*attached);
    return out;
  }

  // Robot-robot pairs to check: links far enough apart along the chain; the carried object
  // against everything but the links at the end of the arm that hold it.
  bool Checked(const Part& a, const Part& b) const {
    return std::abs(a.joint - b.joint) > robot.self_exclusion;
  }

  template <typename Visit>
  void ForEachPair(const std::vector<Posed>& posed, Visit&& visit) const {
    for (size_t i = 0; i < posed.size(); ++i) {
      // The base's own shapes cannot move: they are checked against the arm only.
      const bool moves = posed[i].part->joint >= 0;
      if (moves)
        for (const auto& f : fixtures) visit(posed[i], *f.second, f.first.name);
      for (size_t j = i + 1; j < posed.size(); ++j)
        if (Checked(*posed[i].part, *posed[j].part)) visit(posed[i], posed[j].object, posed[j].part->name);
    }
  }
};

CollisionWorld::CollisionWorld(SerialChain chain, RobotGeometry robot) : impl_(std::make_unique<Impl>()) {
  impl_->chain = std::move(chain);
  impl_->robot = std::move(robot);
  for (size_t k = 0; k < impl_->robot.shapes.size(); ++k) {
    const auto& s = impl_->robot.shapes[k];
    Part p;
    p.name = s.shape.name.empty() ? "link" + std::to_string(s.joint) + "_shape" + std::to_string(k) : s.shape.name;
    p.joint = s.joint;
    p.shape = s.shape;
    p.geometry = MakeGeometry(s.shape);
    impl_->parts.push_back(std::move(p));
  }
}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

const SerialChain& CollisionWorld::chain() const { return impl_->chain; }

void CollisionWorld::AddFixture(const CollisionShape& shape_B) {
  auto object = std::make_unique<fcl::CollisionObjectd>(MakeGeometry(shape_B), fcl::Transform3d(shape_B.X_FS));
  object->computeAABB();
  impl_->fixtures.emplace_back(shape_B, std::move(object));
}

int CollisionWorld::RemoveFixture(const std::string& name) {
  auto& f = impl_->fixtures;
  const auto end = std::remove_if(f.begin(), f.end(), [&](const auto& x) { return x.first.name == name; });
  const int removed = static_cast<int>(f.end() - end);
  f.erase(end, f.end());
  return removed;
}

Expected<size_t> CollisionWorld::SetOctomap(const std::vector<SensorScan>& scans, double resolution_m,
                                            const VecX& q_robot, double robot_padding_m, double fixture_padding_m,
                                            double robot_depth_padding_m) {
  if (!(resolution_m > 0)) return MakeError(ErrorCode::kInvalidArgument, "octomap: resolution must be positive");
  if (!(robot_padding_m >= 0) || !(fixture_padding_m >= 0) || !(robot_depth_padding_m >= 0))
    return MakeError(ErrorCode::kInvalidArgument, "octomap: paddings must be non-negative (robot " +
                                                      std::to_string(robot_padding_m) + ", fixture " +
                                                      std::to_string(fixture_padding_m) + ", robot depth " +
                                                      std::to_string(robot_depth_padding_m) + " m)");
  for (const SensorScan& scan : scans)
    if (!scan.sensor_B.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "octomap: a sensor origin is not finite");
  if (q_robot.size() != impl_->chain.dof() || !q_robot.allFinite())
    return MakeError(ErrorCode::kInvalidArgument, "octomap: the robot configuration has " +
                                                      std::to_string(q_robot.size()) + " values for " +
                                                      std::to_string(impl_->chain.dof()) + " joints, or a NaN");
  const std::vector<Pose> X_BJ = JointPoses(impl_->chain, q_robot);
  std::vector<Pose> X_BS;
  for (const auto& p : impl_->parts) X_BS.push_back(Impl::PoseOf(p, X_BJ));
  std::vector<double> reach;  // each part's bounding radius, padded
  for (const auto& part : impl_->parts) reach.push_back(BoundingRadius(part.shape) + robot_padding_m);
  // Steps along a ray no longer than the padding, so that the march cannot step over a part.
  const double step = std::max(1e-3, std::min(resolution_m / 2, robot_padding_m));
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  size_t kept = 0;
  for (const SensorScan& scan : scans) {
    octomap::Pointcloud cloud;
    // The robot's own image: near it, or (the depth noise is along the ray) in front of it along
    // the ray by up to robot_depth_padding_m.
    const auto robot_image = [&](const Vec3& p) {
      const Vec3 behind = p + (p - scan.sensor_B).normalized() * robot_depth_padding_m;
      for (size_t k = 0; k < impl_->parts.size(); ++k) {
        if (SegmentDistance(p, behind, X_BS[k].translation()) > reach[k]) continue;
        if (NearShape(impl_->parts[k].shape, X_BS[k], p, robot_padding_m)) return true;
        for (double t = step; t < robot_depth_padding_m + step / 2; t += step)
          if (NearShape(impl_->parts[k].shape, X_BS[k], p + (behind - p) * std::min(1.0, t / robot_depth_padding_m),
                        robot_padding_m))
            return true;
      }
      return false;
    };
    for (const auto& p : scan.points_B) {
      if (!p.allFinite()) continue;
      if (robot_image(p)) continue;
      const bool fixture = std::any_of(impl_->fixtures.begin(), impl_->fixtures.end(), [&](const auto& f) {
        return NearShape(f.first, f.first.X_FS, p, fixture_padding_m);
      });
      if (fixture) continue;
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      ++kept;
    }
    // Each scan carves free space along its own rays; a cell one sensor saw occupied and another
    // saw through once stays occupied (log-odds 0.85 - 0.41 > 0).
    // OctoMap's insertPointCloud calls omp_set_num_threads(1) and leaves it so, which made every
    // later OpenMP loop (perception) single-threaded: the caller's thread count is restored.
    const int threads = omp_get_max_threads();
    const Vec3& o = scan.sensor_B;
    tree->insertPointCloud(cloud, octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                   static_cast<float>(o.z())));
    omp_set_num_threads(threads);
  }
  impl_->voxels.clear();
  impl_->voxel_tree = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  std::vector<fcl::CollisionObjectd*> objects;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = Vec3(it.getX(), it.getY(), it.getZ());
    impl_->voxels.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(size, size, size), X));
    impl_->voxels.back()->computeAABB();
    objects.push_back(impl_->voxels.back().get());
  }
  impl_->voxel_tree->registerObjects(objects);
  impl_->voxel_tree->setup();
  return kept;
}

void CollisionWorld::Attach(const CollisionShape& shape_in_frame, int frame, std::optional<HeldLoad> load) {
  const ChainFrame& f = impl_->chain.frames.at(static_cast<size_t>(frame));
  Part p;
  p.name = shape_in_frame.name.empty() ? "carried" : shape_in_frame.name;
  p.joint = f.joint;
  p.shape = shape_in_frame;
  p.shape.X_FS = f.X_JF * shape_in_frame.X_FS;
  p.geometry = MakeGeometry(shape_in_frame);
  impl_->attached = std::move(p);
  impl_->attached_frame = frame;
  impl_->attached_load = std::move(load);
}

void CollisionWorld::Detach() {
  impl_->attached.reset();
  impl_->attached_load.reset();
}

const std::optional<HeldLoad>& CollisionWorld::CarriedLoad() const { return impl_->attached_load; }

std::optional<Pose> CollisionWorld::CarriedFramePose(const VecX& q) const {
  if (!impl_->attached) return std::nullopt;
  return ForwardKinematics(impl_->chain, q, impl_->attached_frame);
}

std::optional<Pose> CollisionWorld::CarriedPose(const VecX& q) const {
  if (!impl_->attached) return std::nullopt;
  const Part& p = *impl_->attached;
  return impl_->PoseOf(p, JointPoses(impl_->chain, q));
}

namespace {

void CheckConfiguration(const SerialChain& chain, const VecX& q) {
  if (q.size() != chain.dof() || !q.allFinite())
    throw RestockError(MakeError(ErrorCode::kInvalidArgument, "collision check: " + std::to_string(q.size()) +
                                                                  " joint values (or a NaN) for " +
                                                                  std::to_string(chain.dof()) + " joints"));
}

}  // namespace

CollisionReport CollisionWorld::Check(const VecX& q) const {
  CheckConfiguration(impl_->chain, q);
  const auto posed = impl_->PoseAll(q);
  CollisionReport r;
  r.clearance_m = std::numeric_limits<double>::infinity();
  impl_->ForEachPair(posed, [&](const Impl::Posed& a, const fcl::CollisionObjectd& b, const std::string& other) {
    if (r.colliding) return;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(&a.object, &b, request, result) > 0) {
      r.colliding = true;
      r.clearance_m = 0;
      r.robot_part = a.part->name;
      r.other = other;
      // Where, for the error messages: asked only once a collision is known (it costs more).
      fcl::CollisionRequestd contact_request(1, true);
      fcl::CollisionResultd contacts;
      if (fcl::collide(&a.object, &b, contact_request, contacts) > 0) r.where_B = contacts.getContact(0).pos;
    }
  });
  if (r.colliding || !impl_->voxel_tree) return r;
  for (const auto& a : posed) {
    if (a.part->joint < 0) continue;  // the base cannot move out of the map's way
    VoxelCollision hit;
    impl_->voxel_tree->collide(const_cast<fcl::CollisionObjectd*>(&a.object), &hit, &VoxelCollisionCallback);
    if (hit.colliding) {
      r.colliding = true;
      r.clearance_m = 0;
      r.robot_part = a.part->name;
      r.other = "octomap";
      r.where_B = hit.where;
      break;
    }
  }
  return r;
}

CollisionReport CollisionWorld::Clearance(const VecX& q) const {
  return Clearance(q, std::numeric_limits<double>::infinity());
}

CollisionReport CollisionWorld::Clearance(const VecX& q, double cap_m) const {
  CheckConfiguration(impl_->chain, q);
  const auto posed = impl_->PoseAll(q);
  CollisionReport r;
  r.clearance_m = cap_m;
  impl_->ForEachPair(posed, [&](const Impl::Posed& a, const fcl::CollisionObjectd& b, const std::string& other) {
    // Boxes apart by more than the cap cannot bring the minimum below it.
    if (std::isfinite(cap_m) && a.object.getAABB().distance(b.getAABB()) > cap_m) return;
    bool colliding = false;
    const double d = SignedDistance(a.object, b, &colliding);
    r.colliding = r.colliding || colliding;
    if (d < r.clearance_m) {
      r.clearance_m = d;
      r.robot_part = a.part->name;
      r.other = other;
    }
  });
  if (!impl_->voxel_tree) return r;
  for (const auto& a : posed) {
    if (a.part->joint < 0) continue;
    VoxelDistance near{r.clearance_m};
    impl_->voxel_tree->distance(const_cast<fcl::CollisionObjectd*>(&a.object), &near, &VoxelDistanceCallback);
    if (near.best < r.clearance_m) {
      r.clearance_m = near.best;
      r.colliding = r.colliding || near.colliding;
      r.robot_part = a.part->name;
      r.other = "octomap";
    }
  }
  return r;
}

CollisionReport CollisionWorld::FixtureClearance(const VecX& q, int first_free_joint, double cap_m) const {
  CheckConfiguration(impl_->chain, q);
  const auto posed = impl_->PoseAll(q);
  CollisionReport r;
  r.clearance_m = cap_m;
  for (const auto& a : posed) {
    const bool carried = impl_->attached && a.part == &*impl_->attached;
    if (a.part->joint < 0 || a.part->joint >= first_free_joint || carried) continue;
    for (const auto& f : impl_->fixtures) {
      if (a.object.getAABB().distance(f.second->getAABB()) > r.clearance_m) continue;
      bool colliding = false;
      const double d = SignedDistance(a.object, *f.second, &colliding);
      r.colliding = r.colliding || colliding;
      if (d < r.clearance_m) {
        r.clearance_m = d;
        r.robot_part = a.part->name;
        r.other = f.first.name;
      }
    }
  }
  return r;
}

}  // namespace restock
