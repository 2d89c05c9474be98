#include "sim/planning_scene.h"

#include <Eigen/Geometry>

#include "sim/chain_from_mjcf.h"

namespace restock {

Expected<SerialChain> ArmChain(const World& world) {
  return ChainFromModel(world.model(), "base_link", {"tcp", "tool0", "prox1", "prox2", "prox3", "prox4"});
}

Expected<std::vector<CollisionShape>> StaticFixtures(const World& world) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  std::vector<CollisionShape> out;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_bodyid[i] != 0 || (m->geom_contype[i] == 0 && m->geom_conaffinity[i] == 0)) continue;
    const char* gname = mj_id2name(m, mjOBJ_GEOM, i);
    CollisionShape s;
    s.name = gname ? gname : "fixture" + std::to_string(i);
    s.X_FS.translation() = Vec3(d->geom_xpos + 3 * i);
    s.X_FS.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * i);
    const mjtNum* size = m->geom_size + 3 * i;
    switch (m->geom_type[i]) {
      case mjGEOM_PLANE:  // a slab under the floor, as wide as the plane's extent (or 8 m)
        s.type = CollisionShape::Type::kBox;
        s.size = Vec3(size[0] > 0 ? 2 * size[0] : 8.0, size[1] > 0 ? 2 * size[1] : 8.0, 0.1);
        s.X_FS.translation() -= s.X_FS.linear().col(2) * 0.05;
        break;
      case mjGEOM_BOX: s.type = CollisionShape::Type::kBox; s.size = 2 * Vec3(size[0], size[1], size[2]); break;
      case mjGEOM_SPHERE: s.type = CollisionShape::Type::kSphere; s.size = Vec3(size[0], 0, 0); break;
      case mjGEOM_CAPSULE: s.type = CollisionShape::Type::kCapsule; s.size = Vec3(size[0], 2 * size[1], 0); break;
      case mjGEOM_CYLINDER: s.type = CollisionShape::Type::kCylinder; s.size = Vec3(size[0], 2 * size[1], 0); break;
      default:
        return MakeError(ErrorCode::kInvalidArgument, "static fixtures: geom '" + s.name +
                                                          "' is not a plane, box, sphere, capsule or cylinder");
    }
    out.push_back(s);
  }
  return out;
}

Expected<CollisionWorld> SceneCollisionWorld(const World& world) {
  auto chain = ArmChain(world);
  if (!chain.ok()) return chain.error();
  VecX q(chain.value().dof());
  for (int i = 0; i < q.size(); ++i) q[i] = world.data()->qpos[world.ids().arm_qpos[i]];
  auto geometry = RobotGeometryFromModel(world.model(), world.data(), chain.value(), q);
  if (!geometry.ok()) return geometry.error();
  auto fixtures = StaticFixtures(world);
  if (!fixtures.ok()) return fixtures.error();
  CollisionWorld w(chain.value(), geometry.value());
  for (const auto& f : fixtures.value()) w.AddFixture(f);
  return w;
}

}  // namespace restock
