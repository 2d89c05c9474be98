// The simulated soft fingertip pads: what each measures (the contact wrench in its own frame and a
// taxel pressure map, from MuJoCo's contact forces on the pad geom), and the soft-contact law
// their contacts follow (docs/world.md):
//   contact patch radius   a = delta f_n^gamma
//   pressure over it       p(rho) ~ (1 - (rho / a)^4)^(1/4)
//   torsional limit        tau_max = 2 xi nu mu a f_n = 2 xi nu mu delta f_n^(1 + gamma)
// MuJoCo's condim-6 contact limits torsion to mu_torsion f_n with a constant mu_torsion; the law
// makes it grow as f_n^(1 + gamma) by setting the pad geom's torsional friction to 2 xi nu mu a
// before every physics step, from the normal force of the step before.
#pragma once

#include <mujoco/mujoco.h>

#include "core/backend/robot_backend.h"

namespace restock {

/// The taxel grid laid over the pad face (x along the finger, y across it).
struct TaxelGrid {
  int rows = 5, cols = 5;
  double pitch_m = 0.005;  // 5 x 5 taxels over the 25 x 25 mm pad face
};

/// The soft-contact law of the simulated pads (ref. [2]'s constants for its pads; docs/world.md).
struct PadContactLaw {
  double delta_m = 0.004353;
  double gamma = 0.2569;
  double xi_nu = 0.3177;          // k = 4 pressure
  double min_force_n = 0.05;      // the law's radius at lighter touches is that of this force
};

/// Patch radius at normal force f_n.
double PadContactRadius(const PadContactLaw& law, double normal_force_n);

/// The torsional friction `pad_geom` should have for its contacts' total normal force now and their
/// sliding friction: 2 xi nu mu a(f_n) (World::SetTorsionalFriction applies it).
double PadTorsionalFriction(const mjModel* m, const mjData* d, int pad_geom, const PadContactLaw& law);

/// The least normal force at which one pad holds a tangential load f_t and a moment tau in the
/// simulator: MuJoCo's elliptic cone (f_t / (mu f))^2 + (tau / (mu_t(f) f))^2 <= 1 with the law's
/// mu_t(f) = 2 xi nu mu a(f), solved by bisection. The judge's "static minimum" of a grasp.
double PadHoldingForce(const PadContactLaw& law, double mu, double tangential_force_n, double torsional_moment_nm);

/// Sums every contact on `pad_geom` into the wrench the object applies to the pad, expressed in the
/// pad site's frame, and spreads each contact's normal force over the taxels as the law's pressure
/// over its patch.
PadReading ReadPad(const mjModel* m, const mjData* d, int pad_geom, int pad_site,
                   const TaxelGrid& grid, const PadContactLaw& law = {});

}  // namespace restock
