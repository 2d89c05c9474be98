// A RobotBackend over the links a real cell provides (docs/backend.md): the robot controller's
// Simple Message motion and state connections, as MotoROS serves them, and the restock sensor
// link for the gripper, the proximity sensors and the cameras. `restock serve` gives the same
// three links from the simulator.
//
// Cycles: the controller publishes one tick a cycle (JOINT_FEEDBACK, then the sensors' topics with
// the same clock's stamp); WaitForNextCycle returns at the next whole tick, and the Read* calls
// return that tick until the next one, as the simulator's do within a cycle.
//
// Motion: each SendJointCommand is one JOINT_TRAJ_PT_FULL of a stream. The first command after a
// pause starts a trajectory (MOTO_MOTION_CTRL START_TRAJ_MODE, awaited; then point 0 at the held
// set point, sent with the command's point), as MotoROS requires. A command is checked with
// ValidateJointCommand on the float32 values that go on the wire, so no command outside the
// limits ever leaves this client.
//
// Link loss: a monitor thread reads every link. No feedback for `link_timeout_s` (or a closed
// connection) declares the link lost: MOTO_MOTION_CTRL STOP_MOTION goes out at once, and every
// later call fails with kLinkLost. Reconnecting is an explicit call, logged, never automatic.
//
// Thread-safety: one control thread calls the RobotBackend methods; the monitor is internal.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/backend/robot_backend.h"
#include "core/backend/sensor_link.h"
#include "core/backend/simple_message.h"
#include "core/backend/tcp_link.h"

namespace restock {

struct RemoteOptions {
  std::string host = "127.0.0.1";
  int motion_port = simple_message::kMotionPort;  // state: motion + 1
  std::string sensor_host;                         // the sensor bridge (empty: `host`)
  int sensor_port = 0;                             // (0: motion + 2)
  simple_message::ByteOrder order = simple_message::ByteOrder::kLittleEndian;  // MotoROS's
  double connect_timeout_s = 5;
  double link_timeout_s = 0.06;    // no feedback for 3 cycles: lost (ours; a stop within 100 ms)
  double reply_timeout_s = 1.0;    // for motion-control requests (ours)
  double capture_timeout_s = 60;   // a depth frame; the simulator's clock stops while it renders
  double resume_gap_s = 0.05;      // a command after a longer pause starts a new trajectory (ours)
  int robot_id = 0;                // MotoROS control group
};

/// "remote://HOST:PORT" (PORT is the motion port) or "remote://HOST:PORT?sensors=HOST2:PORT2"
/// (the sensor bridge elsewhere) into options; the error names the part.
Expected<RemoteOptions> ParseRemoteUrl(const std::string& url);

/// One thing the link did, for the log: wall seconds since connecting and what happened.
struct LinkEvent {
  double wall_s = 0;
  std::string what;
};

/// What the link measured.
struct LinkStats {
  int ticks = 0;               // whole ticks received
  int skipped_ticks = 0;       // ticks WaitForNextCycle stepped over (the client was late)
  int trajectories = 0;        // trajectories started
  int points_sent = 0;         // JOINT_TRAJ_PT_FULL messages, resends included
  int busy_replies = 0;        // points the controller asked to be sent again
  int refused_points = 0;      // points the controller refused (INVALID, NOT_READY)
  double loss_detected_wall_s = -1;  // when the monitor declared the link lost (-1: never)
  double last_feedback_wall_s = -1;  // the last feedback before that
  double stop_sent_wall_s = -1;      // when STOP_MOTION left (-1: it could not be sent)
  double max_point_round_trip_s = 0; // the longest from sending a point to its SUCCESS reply
};

class RemoteBackend final : public RobotBackend {
 public:
  /// Connects the three links and reads the cell's description; the error names the link.
  static Expected<std::unique_ptr<RemoteBackend>> Connect(const RemoteOptions& options);
  ~RemoteBackend() override;
  RemoteBackend(const RemoteBackend&) = delete;
  RemoteBackend& operator=(const RemoteBackend&) = delete;

  const BackendInfo& Info() const override { return info_; }
  double Now() const override;
  /// When a reading shows a set point sent: one period for the cell to play it, plus the longest
  /// point round trip of the last second and their spread (the backlog a late point leaves in
  /// the controller's queue), rounded up to whole periods.
  double CommandDelayS() const override;
  Expected<JointState> ReadJointState() override;
  Status SendJointCommand(const JointCommand& command) override;
  Expected<ProximityReading> ReadProximity() override;
  Expected<GripperReading> ReadGripper() override;
  Status SendGripperCommand(const GripperCommand& command) override;
  Expected<DepthFrame> CaptureDepth(const std::string& camera) override;
  Expected<double> WaitForNextCycle() override;

  /// After a lost link: closes every link and connects again, logging `why`. The arm is where the
  /// controller stopped it; the caller decides whether its task can go on.
  Status Reconnect(const std::string& why);
  bool link_lost() const;
  std::vector<LinkEvent> events() const;
  LinkStats stats() const;
  /// The simulator's state of the tick stamped `stamp_s` (sensor_link::SimState), waiting up to
  /// `wait_s` for it; nothing when the cell is real or the tick's state never came.
  std::optional<std::vector<uint8_t>> SimulatorState(double stamp_s, double wait_s);

  /// Called for each event as it happens (from either thread); set before the first call.
  void set_event_sink(std::function<void(const LinkEvent&)> sink);

 private:
  struct Tick {
    double stamp_s = -1;
    JointState joints;
    GripperReading gripper;
    ProximityReading proximity;
  };
  using WallClock = std::chrono::steady_clock;

  explicit RemoteBackend(const RemoteOptions& options);
  Status Open();
  void CloseLinks();
  void Monitor();
  void Handle(MessageChannel& channel, const simple_message::Message& m);
  void CompleteTick();  // under mutex_
  void DeclareLost(const std::string& why);  // under mutex_
  void KeepRoundTrip(int32_t sequence);       // under mutex_: a point's SUCCESS came back
  void Log(const std::string& what);          // under mutex_
  Status SendOn(MessageChannel& channel, const simple_message::Message& m);
  Status SendOrLose(MessageChannel& channel, const simple_message::Message& m);  // a failed send loses the link
  Status CheckLink() const;
  /// The motion reply filed under `key`, once it says SUCCESS; `what` names the request in errors.
  Expected<simple_message::MotionReply> AwaitSuccess(int32_t key, const std::string& what);
  Status StartTrajectory();
  Status SendPoint(const std::vector<float>& q);
  void RefreshIfStale();
  template <typename T>
  Expected<T> ReadTick(T Tick::*reading);  // one reading of this cycle's tick
  Error Lost() const;  // under mutex_
  double WallSince(WallClock::time_point t) const;

  const RemoteOptions options_;
  const WallClock::time_point started_ = WallClock::now();
  BackendInfo info_;
  MessageChannel motion_, state_, sensor_;
  std::mutex send_mutex_;  // both threads write the motion link

  mutable std::mutex mutex_;  // guards everything below it
  std::condition_variable changed_;
  std::deque<simple_message::JointFeedback> feedback_;  // newest last, a few cycles of each
  std::deque<GripperReading> grippers_;
  std::deque<ProximityReading> proximities_;
  std::deque<sensor_link::SimState> sim_states_;
  Tick newest_;                 // the newest whole tick
  std::map<int32_t, simple_message::MotionReply> ctrl_replies_;  // by request sequence
  std::map<uint32_t, sensor_link::CaptureReply> captures_;       // by request sequence
  std::map<int32_t, simple_message::JointTrajPtFull> unacknowledged_;  // points by sequence
  std::map<int32_t, WallClock::time_point> point_sent_wall_;          // when each was first sent
  std::deque<double> point_round_trips_s_;  // the last second's SUCCESS replies, newest last
  bool capture_pending_ = false;
  bool point_refused_ = false;  // the controller refused a point since the last command
  std::vector<float> acknowledged_point_;  // the last point the controller took
  bool lost_ = false;
  std::string lost_why_;
  WallClock::time_point last_feedback_;
  std::vector<LinkEvent> events_;
  std::function<void(const LinkEvent&)> sink_;
  LinkStats stats_;
  bool stop_monitor_ = false;
  std::thread monitor_;

  // The control thread's own state.
  Tick current_;                 // what Read* return this cycle
  WallClock::time_point current_taken_;
  bool trajectory_active_ = false;
  int32_t point_sequence_ = 0;
  std::vector<float> last_point_;  // the last set point sent (the controller holds it)
  WallClock::time_point last_point_wall_;
  int32_t ctrl_sequence_ = 0;
  uint32_t capture_sequence_ = 0;
};

}  // namespace restock
