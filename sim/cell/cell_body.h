// The body a task or a plan drives, and the world that stands for it: the simulator in this
// process, or a cell over its links (docs/backend.md) with a twin of its world, built from the same
// scenario and seed and synced from the cell's SIM_STATE (sim/cell/truth_snapshot.h).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "sim/cell/mujoco_backend.h"
#include "sim/cell/remote_cell.h"
#include "sim/sensors/renderer.h"

namespace restock {

class CellBody {
 public:
  /// What to do when the cell sends no ground truth at first, as a real cell does not: refuse
  /// (a run judged from ground truth cannot be judged), or keep the twin as the scenario describes
  /// it (a plan, whose pictures need a world).
  enum class WithoutTruth { kRefuse, kAsDescribed };

  /// `backend` "sim" settles `world` and runs it here; remote://HOST:PORT connects and syncs the
  /// twin once. Throws RestockError naming the backend when the cell cannot be reached, serves
  /// another scene, or (kRefuse) sends no state.
  CellBody(const std::string& backend, std::unique_ptr<World> world, GlContext& gl, WithoutTruth without);
  CellBody(const CellBody&) = delete;
  CellBody& operator=(const CellBody&) = delete;

  RobotBackend& robot() { return sim_ ? static_cast<RobotBackend&>(*sim_) : *remote_; }
  /// The served world in-process, or the twin.
  World& world() { return sim_ ? sim_->mutable_world() : *twin_; }
  MujocoBackend* sim() { return sim_.get(); }
  const RemoteBackend* remote() const { return remote_.get(); }
  /// Over a link: whether the twin holds the cell's state (false: as described).
  bool twin_synced() const { return twin_synced_; }
  /// Brings the twin to the cell's tick (nothing to do in-process); an error leaves it at the
  /// last tick it saw.
  const std::function<Status()>& sync() const { return sync_; }
  /// Draws world(): the simulator's renderer, or one made for the twin when first asked.
  Renderer* renderer();

 private:
  std::string url_;
  GlContext& gl_;
  std::unique_ptr<MujocoBackend> sim_;
  std::unique_ptr<RemoteBackend> remote_;
  std::unique_ptr<World> twin_;
  std::unique_ptr<Renderer> twin_renderer_;
  bool twin_synced_ = false;
  std::function<Status()> sync_ = [] { return Status::Ok(); };
};

}  // namespace restock
