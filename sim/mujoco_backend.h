// The MuJoCo world as a RobotBackend: a 50 Hz joint-position stream tracked by the joint servos at
// the physics rate, the gripper's opening and grasp-force loops, and the simulated sensors.
#pragma once

#include <memory>
#include <random>

#include "core/backend/robot_backend.h"
#include "sim/gl_context.h"
#include "sim/renderer.h"
#include "sim/soft_pads.h"
#include "sim/world.h"

namespace restock {

class MujocoBackend final : public RobotBackend {
 public:
  /// Takes the world; borrows the GL context (may be null: then CaptureDepth is unavailable).
  MujocoBackend(std::unique_ptr<World> world, GlContext* gl);
  ~MujocoBackend() override;

  const BackendInfo& Info() const override { return info_; }
  double Now() const override;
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

  /// Makes every later call fail with kLinkLost, as a dropped robot link would.
  void InjectLinkLoss() { link_lost_ = true; }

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
  std::mt19937_64 noise_rng_;
  bool link_lost_ = false;
  std::string fault_;  // why the simulator stopped, when it did
};

}  // namespace restock
