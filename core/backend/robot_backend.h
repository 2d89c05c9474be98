// The one door between the robot's brain (core/) and a body: the MuJoCo world in sim/, or a real
// robot over a link. Every reading carries the backend clock's timestamp; every call that can fail
// returns an explicit Error; no call relies on hidden global state.
//
// Thread-safety: a backend is driven by one control thread; implementations need not lock.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace restock {

/// A joint of the arm as the backend describes it.
struct JointInfo {
  std::string name;          // "S", "L", "E", "U", "R", "B", "T"
  double lower_rad = 0;      // position limits
  double upper_rad = 0;
  double max_velocity_rad_s = 0;
};

/// A depth camera the backend can capture from.
struct CameraInfo {
  std::string name;               // "tray", "workspace"
  CameraIntrinsics intrinsics;
  Pose X_BC_nominal;              // mounting pose in the robot base frame as installed (not
                                  // calibrated: perception refines it)
  double min_range_m = 0, max_range_m = 0;
};

/// A proximity sensor on the gripper: a ray along +z of its frame.
struct ProximityInfo {
  std::string name;               // "prox1".."prox4" as numbered in the paper's Figure 19
  std::string frame;              // kinematic frame the sensor is mounted on
  double max_range_m = 0;         // readings beyond it report `out_of_range_value_m`
  double out_of_range_value_m = 0;
};

/// Static facts about the robot; fixed for the backend's lifetime.
struct BackendInfo {
  std::vector<JointInfo> joints;
  std::vector<CameraInfo> cameras;
  std::vector<ProximityInfo> proximity;
  double command_period_s = 0.02;  // joint commands are streamed at 1 / period (50 Hz)
  double gripper_max_opening_m = 0.055;
  double gripper_max_force_n = 0;
  int taxel_rows = 0, taxel_cols = 0;
  double taxel_pitch_m = 0;
};

/// Arm joint positions and velocities at `stamp_s`.
struct JointState {
  double stamp_s = 0;
  std::vector<double> position_rad;
  std::vector<double> velocity_rad_s;
};

/// One set point of the 50 Hz stream; the backend interpolates between consecutive ones.
struct JointCommand {
  std::vector<double> position_rad;
};

/// The four proximity distances at `stamp_s`, in the order of BackendInfo::proximity.
struct ProximityReading {
  double stamp_s = 0;
  std::array<double, 4> distance_m{};
  std::array<bool, 4> in_range{};
};

/// What one soft fingertip pad feels, in the pad frame P (z: the pad's outward normal, towards the
/// grasped object; x, y in the pad plane, x along the finger towards its tip).
struct PadReading {
  double normal_force_n = 0;                 // >= 0, pushing along -z of P
  Eigen::Vector2d tangential_force_n{0, 0};  // (x, y) in P
  double torsional_moment_nm = 0;            // about z of P
  std::vector<float> taxel_pressure_pa;      // (taxel_rows * taxel_cols), row-major, row 0 at +x
};

/// Both pads of the parallel gripper and the finger opening, at `stamp_s`.
struct GripperReading {
  double stamp_s = 0;
  double opening_m = 0;
  std::array<PadReading, 2> pads;  // [0] left finger (+y of the gripper), [1] right finger
};

/// Gripper command: either go to an opening, or squeeze with a grasp force.
struct GripperCommand {
  enum class Mode { kOpening, kForce };
  Mode mode = Mode::kOpening;
  double opening_m = 0.055;  // for kOpening
  double force_n = 0;        // for kForce: the normal force each pad applies
};

/// A metric depth frame as the camera delivers it.
struct DepthFrame {
  double stamp_s = 0;
  std::string camera;
  DepthImage image;  // intrinsics included; NaN where the camera gives no depth
};

/// The backend interface. Calls that move time forward are explicit: `WaitForNextCycle`.
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;

  virtual const BackendInfo& Info() const = 0;

  /// The backend clock [s]: simulated time, or the robot controller's clock.
  virtual double Now() const = 0;

  /// The longest the backend expects between sending a set point (at reading stamp t) and the
  /// first reading that shows it (stamp t + delay) [s]: one period in-process, more over a link.
  /// The executor checks tracking against the set points sent within it.
  virtual double CommandDelayS() const = 0;

  virtual Expected<JointState> ReadJointState() = 0;
  /// Queues the next 50 Hz set point; rejects wrong sizes, NaNs, limits and over-speed steps.
  virtual Status SendJointCommand(const JointCommand& command) = 0;
  virtual Expected<ProximityReading> ReadProximity() = 0;
  virtual Expected<GripperReading> ReadGripper() = 0;
  virtual Status SendGripperCommand(const GripperCommand& command) = 0;
  virtual Expected<DepthFrame> CaptureDepth(const std::string& camera) = 0;

  /// Blocks until the next command cycle (the simulator steps physics through it); returns the
  /// new time.
  virtual Expected<double> WaitForNextCycle() = 0;
};

/// Checks a joint command against the description and the previous set point; the error names the
/// joint and the value. Shared by every backend so they all reject the same commands.
Status ValidateJointCommand(const BackendInfo& info, const JointCommand& command,
                            const std::vector<double>* previous_position_rad);

/// Checks a gripper command against the gripper's opening and force ranges, naming the value.
Status ValidateGripperCommand(const BackendInfo& info, const GripperCommand& command);

}  // namespace restock
