#include "sim/world/soft_pads.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace restock {
namespace {

constexpr int kTaxelSubsamples = 5;  // per taxel side, to integrate the patch pressure

// Normal force of contact i on its geom1-geom2 pair (MuJoCo's first force component).
double ContactNormalForce(const mjModel* m, const mjData* d, int i) {
  mjtNum f6[6];
  mj_contactForce(m, d, i, f6);
  return std::max<mjtNum>(0, f6[0]);
}

}  // namespace

double PadContactRadius(const PadContactLaw& law, double normal_force_n) {
  return law.delta_m * std::pow(std::max(normal_force_n, law.min_force_n), law.gamma);
}

double PadTorsionalFriction(const mjModel* m, const mjData* d, int pad_geom, const PadContactLaw& law) {
  double fn = 0, mu = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != pad_geom && c.geom2 != pad_geom) continue;
    fn += ContactNormalForce(m, d, i);
    mu = std::max<double>(mu, c.friction[0]);
  }
  if (mu == 0) mu = m->geom_friction[3 * pad_geom];  // no contact yet: the pad's own
  return 2 * law.xi_nu * mu * PadContactRadius(law, fn);
}

double PadHoldingForce(const PadContactLaw& law, double mu, double ft, double tau) {
  auto holds = [&](double f) {
    const double mu_t = 2 * law.xi_nu * mu * PadContactRadius(law, f);
    return std::pow(ft / (mu * f), 2) + std::pow(tau / (mu_t * f), 2) <= 1;
  };
  if (ft <= 0 && tau <= 0) return 0;
  double lo = 1e-6, hi = 1e4;
  for (int k = 0; k < 200 && hi - lo > 1e-9 * hi; ++k) (holds(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  return hi;
}

PadReading ReadPad(const mjModel* m, const mjData* d, int pad_geom, int pad_site,
                   const TaxelGrid& grid, const PadContactLaw& law) {
  using V3 = Eigen::Vector3d;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WP(d->site_xmat + 9 * pad_site);
  const V3 p_WP(d->site_xpos + 3 * pad_site);
  V3 force_P = V3::Zero(), torque_P = V3::Zero();
  PadReading out;
  out.taxel_pressure_pa.assign(static_cast<size_t>(grid.rows) * grid.cols, 0.0f);
  std::vector<double> taxel_force(out.taxel_pressure_pa.size(), 0.0);
  std::vector<double> w(taxel_force.size());

  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != pad_geom && c.geom2 != pad_geom) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    // The contact frame's rows are its axes (normal first, pointing from geom1 to geom2); f6 is
    // the force and moment on geom2. The pad feels its own side of the pair.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(c.frame);
    const double sign = (c.geom2 == pad_geom) ? 1.0 : -1.0;
    const V3 f_W = sign * frame.transpose() * V3(f6[0], f6[1], f6[2]);
    const V3 tau_W = sign * frame.transpose() * V3(f6[3], f6[4], f6[5]);
    const V3 r_P = R_WP.transpose() * (V3(c.pos) - p_WP);
    const V3 f_P = R_WP.transpose() * f_W;
    force_P += f_P;
    torque_P += r_P.cross(f_P) + R_WP.transpose() * tau_W;
    // Spread this contact's normal load over the taxels as the law's pressure over its patch.
    const double fn = std::max(0.0, -f_P.z());
    if (fn <= 0) continue;
    const double a = PadContactRadius(law, fn);
    double wsum = 0;
    for (int r = 0; r < grid.rows; ++r)
      for (int col = 0; col < grid.cols; ++col) {
        const double tx = (0.5 * (grid.rows - 1) - r) * grid.pitch_m;   // row 0 at +x (tip)
        const double ty = (col - 0.5 * (grid.cols - 1)) * grid.pitch_m;
        double cell = 0;
        for (int u = 0; u < kTaxelSubsamples; ++u)
          for (int v = 0; v < kTaxelSubsamples; ++v) {
            const double x = tx + ((u + 0.5) / kTaxelSubsamples - 0.5) * grid.pitch_m;
            const double y = ty + ((v + 0.5) / kTaxelSubsamples - 0.5) * grid.pitch_m;
            const double rho = std::hypot(x - r_P.x(), y - r_P.y()) / a;
            if (rho < 1) cell += std::pow(1 - std::pow(rho, 4), 0.25);
          }
        w[r * grid.cols + col] = cell;
        wsum += cell;
      }
    if (wsum <= 0) continue;  // the patch lies off the taxel grid
    for (size_t k = 0; k < w.size(); ++k) taxel_force[k] += fn * w[k] / wsum;
  }
  const double taxel_area = grid.pitch_m * grid.pitch_m;
  for (size_t k = 0; k < taxel_force.size(); ++k)
    out.taxel_pressure_pa[k] = static_cast<float>(taxel_force[k] / taxel_area);
  out.normal_force_n = std::max(0.0, -force_P.z());
  out.tangential_force_n = force_P.head<2>();
  out.torsional_moment_nm = torque_P.z();
  return out;
}

}  // namespace restock
