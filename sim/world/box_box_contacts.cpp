#include "sim/world/box_box_contacts.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace restock {
namespace {

mjfCollision original_box_box = nullptr;

// Tolerance for a contact point outside a box's faces: MuJoCo places it midway between the
// surfaces, so half the penetration, plus the margin, plus float slack.
bool OnBox(const mjModel* m, const mjData* d, int g, const mjtNum* pos, mjtNum slack) {
  const mjtNum* c = d->geom_xpos + 3 * g;
  const mjtNum* R = d->geom_xmat + 9 * g;
  const mjtNum* half = m->geom_size + 3 * g;
  for (int axis = 0; axis < 3; ++axis) {
    // Column `axis` of the rotation is the box axis in the world frame.
    const mjtNum local = (pos[0] - c[0]) * R[axis] + (pos[1] - c[1]) * R[3 + axis] + (pos[2] - c[2]) * R[6 + axis];
    if (std::fabs(local) > half[axis] + slack) return false;
  }
  return true;
}

int GuardedBoxBox(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const int n = original_box_box(m, d, con, g1, g2, margin);
  const mjtNum* s1 = m->geom_size + 3 * g1;
  const mjtNum* s2 = m->geom_size + 3 * g2;
  const mjtNum smallest = std::min({s1[0], s1[1], s1[2], s2[0], s2[1], s2[2]});
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    const mjtNum depth = -con[k].dist;
    const mjtNum slack = std::max<mjtNum>(depth, 0) / 2 + margin + 1e-4;
    if (depth > 2 * smallest || !OnBox(m, d, g1, con[k].pos, slack) || !OnBox(m, d, g2, con[k].pos, slack)) continue;
    if (kept != k) con[kept] = con[k];
    ++kept;
  }
  return kept;
}

}  // namespace

void InstallBoxBoxGuard() {
  static std::once_flag once;
  std::call_once(once, [] {
    original_box_box = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX];
    mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = GuardedBoxBox;
  });
}

}  // namespace restock
