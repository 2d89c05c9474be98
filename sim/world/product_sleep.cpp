#include "sim/world/product_sleep.h"

#include <cmath>

#include "sim/world/chain_from_mjcf.h"

namespace restock {

ProductSleep::ProductSleep(World& world, const SleepConfig& config) : world_(world), config_(config) {
  if (!(config.still_speed_m_s > 0) || !(config.still_time_s >= 0) || !(config.wake_distance_m >= 0) ||
      !(config.moved_m > 0))
    ThrowInvalid("product sleep: speeds, times and distances must be positive");
  const mjModel* m = world.model();
  for (int g = 0; g < m->ngeom; ++g)
    if (IsInSubtree(m, m->geom_bodyid[g], world.ids().base_body) && IsCollisionGeom(m, g))
      robot_geoms_.push_back(g);
  for (const auto& info : world.ids().products) {
    Product p;
    p.body = info.body;
    const int joint = m->body_jntadr[p.body];
    if (m->body_jntnum[p.body] != 1 || m->jnt_type[joint] != mjJNT_FREE)
      ThrowInvalid("product sleep: product '" + info.instance + "' is not a free body");
    p.qpos = m->jnt_qposadr[joint];
    p.dof = m->jnt_dofadr[joint];
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != p.body) continue;
      p.radius_m = std::max(p.radius_m, Eigen::Map<const Vec3>(m->geom_pos + 3 * g).norm() + m->geom_rbound[g]);
      if (!IsCollisionGeom(m, g)) continue;
      p.geoms.push_back(g);
      p.contype.push_back(m->geom_contype[g]);
      p.conaffinity.push_back(m->geom_conaffinity[g]);
    }
    products_.push_back(p);
  }
}

double ProductSleep::Speed(const Product& p) const {
  const mjtNum* v = world_.data()->qvel + p.dof;  // linear velocity of the origin, angular velocity
  return Eigen::Map<const Vec3>(v).norm() + p.radius_m * Eigen::Map<const Vec3>(v + 3).norm();
}

bool ProductSleep::Near(const Product& p, const double* centre, double radius) const {
  const Vec3 c(world_.data()->xpos + 3 * p.body);
  return (c - Eigen::Map<const Vec3>(centre)).norm() < p.radius_m + radius + config_.wake_distance_m;
}

bool ProductSleep::RobotNear(const Product& p) const {
  const mjModel* m = world_.model();
  for (int g : robot_geoms_)
    if (Near(p, world_.data()->geom_xpos + 3 * g, m->geom_rbound[g])) return true;
  return false;
}

void ProductSleep::SetAsleep(Product& p, bool asleep) {
  mjData* d = world_.data();
  p.asleep = asleep;
  p.still_steps = 0;
  for (size_t k = 0; k < p.geoms.size(); ++k)
    world_.SetCollisionMasks(p.geoms[k], asleep ? 0 : p.contype[k], asleep ? 0 : p.conaffinity[k]);
  for (int i = 0; i < 6; ++i) d->qfrc_applied[p.dof + i] = 0;
  if (asleep) p.rest_qpos.assign(d->qpos + p.qpos, d->qpos + p.qpos + 7);
}

void ProductSleep::Wake(int body) {
  for (Product& p : products_)
    if (p.body == body && p.asleep) SetAsleep(p, false);
}

int ProductSleep::asleep() const {
  int n = 0;
  for (const Product& p : products_) n += p.asleep;
  return n;
}

bool ProductSleep::IsAsleep(int body) const {
  for (const Product& p : products_)
    if (p.body == body) return p.asleep;
  return false;
}

void ProductSleep::BeforeStep() {
  mjData* d = world_.data();
  // Each product's speed once: nothing below changes a velocity before the sleepers are held.
  std::vector<char> moving(products_.size());
  for (size_t i = 0; i < products_.size(); ++i) moving[i] = Speed(products_[i]) >= config_.still_speed_m_s;
  // Wake: moved by a hand, the robot near, or a moving product near (again for each one woken,
  // so a row of touching products wakes together).
  for (Product& p : products_) {
    if (!p.asleep) continue;
    double moved = 0;
    for (int i = 0; i < 7; ++i) moved = std::max(moved, std::fabs(d->qpos[p.qpos + i] - p.rest_qpos[i]));
    if (moved > config_.moved_m || RobotNear(p)) SetAsleep(p, false);
  }
  for (bool woke = true; woke;) {
    woke = false;
    for (Product& p : products_) {
      if (!p.asleep) continue;
      for (size_t j = 0; j < products_.size(); ++j) {
        const Product& q = products_[j];
        if (!q.asleep && (moving[j] || q.still_steps == 0) && Near(p, d->xpos + 3 * q.body, q.radius_m)) {
          SetAsleep(p, false);
          woke = true;
          break;
        }
      }
    }
  }
  // Sleep: still long enough, with nothing awake and moving near.
  const int still_steps = static_cast<int>(std::lround(config_.still_time_s / world_.model()->opt.timestep));
  for (size_t i = 0; i < products_.size(); ++i) {
    Product& p = products_[i];
    if (p.asleep) continue;
    p.still_steps = moving[i] ? 0 : p.still_steps + 1;
    if (p.still_steps < still_steps || RobotNear(p)) continue;
    bool quiet = true;
    for (size_t j = 0; j < products_.size(); ++j)
      if (j != i && !products_[j].asleep && moving[j] && Near(p, d->xpos + 3 * products_[j].body, products_[j].radius_m))
        quiet = false;
    if (quiet) SetAsleep(p, true);
  }
  // Hold the sleepers: no velocity, and their weight carried as their supports did.
  for (const Product& p : products_) {
    if (!p.asleep) continue;
    for (int i = 0; i < 6; ++i) {
      d->qvel[p.dof + i] = 0;
      d->qfrc_applied[p.dof + i] = d->qfrc_bias[p.dof + i];
    }
  }
}

}  // namespace restock
