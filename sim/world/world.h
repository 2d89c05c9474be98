// The compiled scene: an immutable mjModel and the mutable mjData beside it, the scenario they came
// from, and the ids every sensor and controller needs. One owner for the model; not copyable.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sim/scenario/repository_root.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world_builder.h"

namespace restock {

/// Products come to rest for this long before the first capture, in-process and served alike (ours).
constexpr double kSceneSettleS = 0.5;

struct MjModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
struct MjDataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };

/// Indices into the model, looked up once by the robot description's names when the world is
/// built.
struct WorldIds {
  std::vector<int> arm_qpos, arm_dof, arm_actuator;                   // base to tip
  std::array<int, 2> finger_joint{}, finger_qpos{}, finger_dof{}, finger_actuator{};  // left, right
  std::array<int, 2> pad_geom{}, pad_site{};                          // left, right
  std::array<int, 4> proximity_site{};                                // the paper's prox1..prox4
  int tcp_site = -1, gripper_body = -1, base_body = -1;
  std::vector<int> camera;        // per scenario camera, in the scenario's order
  std::vector<int> camera_mount;  // its mount's mocap index (a knock moves it: sim/task/fault_injection.h)
  struct Product {
    std::string instance, label, role;
    int set_id = 0, body = -1;
  };
  std::vector<Product> products;
};

class World {
 public:
  /// Places the products, builds the MJCF and compiles it. Throws RestockError on a bad scenario,
  /// a missing mesh or a MuJoCo compile error (with MuJoCo's message).
  static std::unique_ptr<World> Build(Scenario scenario, const WorldPaths& paths,
                                      const FixtureLayout& layout = {});

  const mjModel* model() const { return model_.get(); }
  mjData* data() { return data_.get(); }
  const mjData* data() const { return data_.get(); }
  /// The simulated time [s] (what code outside sim/ reads instead of mjData).
  double sim_time_s() const { return data_->time; }
  const Scenario& scenario() const { return scenario_; }
  const FixtureLayout& layout() const { return layout_; }
  const WorldIds& ids() const { return ids_; }
  const RobotDescription& robot() const { return scenario_.robot; }

  /// Sets a geom's torsional friction coefficient [m]: one of the two model fields changed at run
  /// time, for the pads' soft-contact law (sim/world/soft_pads.h), since MuJoCo mixes a contact's friction
  /// from its geoms after every collision. Precondition (checked): a valid geom, a finite value >= 0.
  void SetTorsionalFriction(int geom, double mu_torsion_m);

  /// Sets a geom's collision bitmasks: the other, for sleeping products (sim/world/product_sleep.h).
  /// Precondition (checked): a valid geom.
  void SetCollisionMasks(int geom, int contype, int conaffinity);

  /// Puts the arm at the scenario's initial joints, gripper open, products at rest; runs forward.
  void Reset();

  /// Lets the products settle on their supports for `seconds` with the arm held still.
  void Settle(double seconds);

 private:
  World() = default;
  Scenario scenario_;
  FixtureLayout layout_;
  std::unique_ptr<mjModel, MjModelDeleter> model_;
  std::unique_ptr<mjData, MjDataDeleter> data_;
  WorldIds ids_;
};

/// Default paths relative to RepositoryRoot().
WorldPaths DefaultWorldPaths();

}  // namespace restock
