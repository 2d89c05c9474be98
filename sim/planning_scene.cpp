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
    if (m->geom_bodyid[i] != 0 || !IsCollisionGeom(m, i)) continue;
    if (m->geom_type[i] == mjGEOM_PLANE) {
      // A slab under the plane, as wide as its extent (or 8 m).
      const mjtNum* size = m->geom_size + 3 * i;
      const char* gname = mj_id2name(m, mjOBJ_GEOM, i);
      CollisionShape s;
      s.name = gname ? gname : "plane" + std::to_string(i);
      s.type = CollisionShape::Type::kBox;
      s.size = Vec3(size[0] > 0 ? 2 * size[0] : 8.0, size[1] > 0 ? 2 * size[1] : 8.0, 0.1);
      s.X_FS.translation() = Vec3(d->geom_xpos + 3 * i);
      s.X_FS.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * i);
      s.X_FS.translation() -= s.X_FS.linear().col(2) * 0.05;
      out.push_back(s);
      continue;
    }
    auto shape = GeomShape(m, d, i);
    if (!shape.ok()) return MakeError(shape.error().code, "static fixtures: " + shape.error().message);
    out.push_back(shape.value());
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
