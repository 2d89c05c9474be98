#include "sim/sensors/proximity_rays.h"

#include <algorithm>

#include "sim/sensors/depth_noise.h"

namespace restock {

// Geom groups a proximity ray sees: 0 (fixtures, product surfaces) and 1 (arm links); not 2 (the
// gripper itself) nor 3 (collision proxies, whose visual twins are already seen).
constexpr mjtByte kRayGroups[mjNGROUP] = {1, 1, 0, 0, 0, 0};

double RayDistance(const mjModel* m, const mjData* d, int site_id, int* hit_geom) {
  const mjtNum* p = d->site_xpos + 3 * site_id;
  const mjtNum* R = d->site_xmat + 9 * site_id;  // row-major; column 2 is the site's z axis
  const mjtNum dir[3] = {R[2], R[5], R[8]};
  int geom = -1;
  const double dist = mj_ray(m, d, p, dir, kRayGroups, 1, -1, &geom);
  if (hit_geom) *hit_geom = geom;
  return dist;
}

ProximityReading CastProximityRays(const mjModel* m, const mjData* d,
                                   const std::array<int, 4>& site_ids,
                                   const ProximityConfig& config,
                                   const std::array<uint64_t, 8>& noise_words) {
  ProximityReading reading;
  reading.stamp_s = d->time;
  for (int k = 0; k < 4; ++k) {
    double dist = RayDistance(m, d, site_ids[k]);
    if (dist >= 0 && config.noise_std_m > 0)
      dist = std::max(0.0, dist + config.noise_std_m * StandardNormal(noise_words[2 * k], noise_words[2 * k + 1]));
    reading.in_range[k] = dist >= 0 && dist <= config.max_range_m;
    reading.distance_m[k] = reading.in_range[k] ? dist : config.out_of_range_value_m;
  }
  return reading;
}

}  // namespace restock
