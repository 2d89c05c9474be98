// A guard around MuJoCo 2.2.2's box-box collider. On a product box resting flat on the large
// tray deck it sometimes reports contacts metres away from both boxes with penetrations of tens of
// centimetres (seen on scenes/bench_set1.yaml seed 8: a spray bottle kicked off the tray), which
// throws the product. The guard keeps only contacts that lie on both boxes and are shallower
// than the smaller box; every other geom pair is untouched. A soft pad's patch on a box (the pads
// are the only condim-6 geoms) becomes one contact at its centre, as the soft-contact law wants.
#pragma once

namespace restock {

/// Installs the guard in MuJoCo's collision table once per process (idempotent, thread-safe).
void InstallBoxBoxGuard();

}  // namespace restock
