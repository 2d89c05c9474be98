// Sleeping products: MuJoCo 2.2.2 has no sleeping bodies, so a product that has come to rest with
// nothing moving near it is taken out of collision detection and held where it rests, and woken
// the moment the robot or a moving product comes near, or something moves it. Most contacts of a
// scene are products standing still (bench_world --profile: 50 contacts per step); asleep they
// cost nothing. docs/world.md ("Sleeping products") gives the rules and what they cost in accuracy.
#pragma once

#include <vector>

#include "sim/world/world.h"

namespace restock {

/// When a product falls asleep and what wakes it (ours).
struct SleepConfig {
  double still_speed_m_s = 0.002;     // at rest: every point of it slower than this
  double still_time_s = 0.2;          // for this long
  double wake_distance_m = 0.05;      // bounding spheres of the robot or a moving product this close wake it
  double moved_m = 1e-6;              // moved by anything else (a test's hand): awake
};

/// The sleep state of every product of a world. Borrows the world, which must outlive it; the
/// only writer of the products' collision flags.
class ProductSleep {
 public:
  ProductSleep(World& world, const SleepConfig& config = {});

  /// Before each physics step: wakes what must wake, puts to sleep what has rested long enough,
  /// and holds the sleepers still (zero velocity, gravity cancelled).
  void BeforeStep();

  /// Wakes the product with this body at once (something is about to push it). Other bodies:
  /// nothing happens.
  void Wake(int body);

  int asleep() const;  // how many sleep
  bool IsAsleep(int body) const;

 private:
  struct Product {
    int body = -1, qpos = -1, dof = -1;
    double radius_m = 0;               // bounding sphere about the body frame's origin
    std::vector<int> geoms;            // its collision geoms
    std::vector<int> contype, conaffinity;  // theirs when awake
    bool asleep = false;
    int still_steps = 0;
    std::vector<double> rest_qpos;     // where it fell asleep
  };
  double Speed(const Product& p) const;  // fastest point of its bounding sphere [m/s]
  bool Near(const Product& p, const double* centre, double radius) const;
  bool RobotNear(const Product& p) const;
  void SetAsleep(Product& p, bool asleep);

  World& world_;
  SleepConfig config_;
  std::vector<Product> products_;
  std::vector<int> robot_geoms_;
};

}  // namespace restock
