#include "sim/sensors/scene_decorations.h"

namespace restock {

void AddSegment(mjvScene& scene, const Vec3& a, const Vec3& b, const std::array<float, 4>& rgba,
                double width_m) {
  if (scene.ngeom >= scene.maxgeom) return;
  mjvGeom* g = scene.geoms + scene.ngeom;
  mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, rgba.data());
  mjv_makeConnector(g, mjGEOM_CAPSULE, width_m, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  g->category = mjCAT_DECOR;
  ++scene.ngeom;
}

void AddMarker(mjvScene& scene, const Vec3& p, const std::array<float, 4>& rgba, double radius_m) {
  if (scene.ngeom >= scene.maxgeom) return;
  mjvGeom* g = scene.geoms + scene.ngeom;
  const mjtNum size[3] = {radius_m, radius_m, radius_m};
  const mjtNum pos[3] = {p.x(), p.y(), p.z()};
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba.data());
  g->category = mjCAT_DECOR;
  ++scene.ngeom;
}

}  // namespace restock
