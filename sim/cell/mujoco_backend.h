// The MuJoCo world as a RobotBackend: a 50 Hz joint-position stream tracked by the joint servos at
// the physics rate, the gripper's opening and grasp-force loops, and the simulated sensors.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "core/backend/robot_backend.h"
#include "sim/sensors/depth_noise.h"
#include "sim/sensors/gl_context.h"
#include "sim/world/product_sleep.h"
#include "sim/sensors/renderer.h"
#include "sim/world/soft_pads.h"
#include "sim/world/world.h"

namespace restock {

class MujocoBackend final : public RobotBackend {
 public:
  /// Takes the world; borrows the GL context (may be null: then CaptureDepth is unavailable).
  MujocoBackend(std::unique_ptr<World> world, GlContext* gl);
  ~MujocoBackend() override;

  const BackendInfo& Info() const override { return info_; }
  double Now() const override;
  double CommandDelayS() const override { return info_.command_period_s; }  // reached within the cycle
  Expected<JointState> ReadJointState() override;
  Status SendJointCommand(const JointCommand& command) override;
  Expected<ProximityReading> ReadProximity() override;
  Expected<GripperReading> ReadGripper() override;
  Status SendGripperCommand(const GripperCommand& command) override;
  Expected<DepthFrame> CaptureDepth(const std::string& camera) override;
  Expected<double> WaitForNextCycle() override;

  /// Simulation-only access for scoring, tests and pictures (never used by core/).
  const World& world() const { return *world_; }
  World& mutable_world() { return *world_; }
  Renderer* renderer();  // null without a GL context

  // Simulated hardware faults (sim/task/fault_injection.h fires them; never used by core/).

  /// Makes every later call fail with kLinkLost, as a dropped robot link would; the controller
  /// on the robot's side holds the last set point it received, as a real one stops on a timeout.
  void InjectLinkLoss();
  /// Advances the physics with the link down (the arm held at its last set point), so that the
  /// judge sees the world after the arm has come to rest. No-op while the link is up.
  void RunDisconnected(double seconds);

  /// A proximity sensor (0..3) that reads nothing (NaN) or keeps reading `stuck_m`.
  struct ProximityFault {
    enum class Mode { kNone, kDead, kStuck } mode = Mode::kNone;
    double stuck_m = 0;
  };
  void SetProximityFault(int sensor, const ProximityFault& fault);

  /// Every later frame of `camera` loses `regions` random squares of `size_px`, or one given
  /// rectangle (u0, v0, u1, v1), to NaN: a dirty window or sunlight on the pattern.
  struct DepthDropout {
    int regions = 0, size_px = 0;
    std::optional<std::array<int, 4>> rect;
  };
  void SetDepthDropout(const std::string& camera, const DepthDropout& dropout);

  /// Moves camera `index` on its mount by X_delta, given in its optical frame (a knock).
  void KnockCamera(int index, const Pose& X_delta);

  /// Pulls `body` with `force_B` [N] at its centre of mass for `seconds` from now (waking it).
  void Pull(int body, const Vec3& force_B, double seconds);

  /// The set point the servos hold or head for this cycle (a controller's command position).
  const std::vector<double>& setpoint() const { return setpoint_to_; }

  /// How many products sleep now (sim/world/product_sleep.h); 0 when the scenario turns sleeping off.
  int SleepingProducts() const { return sleep_ ? sleep_->asleep() : 0; }

 private:
  void StepPhysics(double alpha);
  Error LinkLost() const;
  std::unique_ptr<World> world_;
  GlContext* gl_;
  std::unique_ptr<Renderer> renderer_;
  BackendInfo info_;
  TaxelGrid taxels_;
  PadContactLaw pad_law_;
  std::vector<double> setpoint_from_, setpoint_to_;  // interpolated across the current cycle
  GripperCommand gripper_;
  // One noise stream per sensor kind, so how often one is read never changes what another sees
  // (a served cell reads the proximity sensors every cycle, a task only while it moves).
  std::mt19937_64 depth_rng_, proximity_rng_;
  DepthCameraModel depth_model_;  // its frame buffers outlive a capture
  bool link_lost_ = false;
  std::array<ProximityFault, 4> proximity_faults_{};
  std::map<std::string, DepthDropout> dropouts_;
  int pull_body_ = -1;
  Vec3 pull_force_ = Vec3::Zero();
  double pull_until_s_ = 0;
  std::optional<ProductSleep> sleep_;  // the scenario's physics.sleep_products
  std::string fault_;  // why the simulator stopped, when it did
};

}  // namespace restock
