// A guard around MuJoCo 2.2.2's box-box collider. On a product box resting flat on the large
// tray deck it sometimes reports contacts metres away from both boxes with penetrations of tens of
// centimetres (seen on scenes/bench_set1.yaml seed 8: a spray bottle kicked off the tray), which
// throws the product. The guard keeps only contacts that lie on both boxes and are shallower
// than the smaller box; every other geom pair is untouched.
#pragma once

namespace restock {

/// Installs the guard in MuJoCo's collision table once per process (idempotent, thread-safe).
void InstallBoxBoxGuard();

}  // namespace restock
