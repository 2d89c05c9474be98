// The simulator as a robot cell (`restock serve`): a MujocoBackend behind the links a real cell
// provides (core/backend/remote_backend.h), so that the same client code drives either.
//
// It behaves as a MotoROS controller does where the client can tell: a motion server on PORT
// (MOTO_MOTION_CTRL, JOINT_TRAJ_PT_FULL answered with MOTO_MOTION_REPLY), a state server on PORT + 1
// (JOINT_FEEDBACK and ROBOT_STATUS every cycle), and the restock sensor link on PORT + 2. One
// cycle of physics runs per controller cycle, paced to wall time; the trajectory queue executes
// one point a cycle; the clock starts at the client's first arm or gripper command. A watchdog stops the arm (it holds the last set point and leaves trajectory
// mode) when set points stop arriving for `setpoint_timeout_s`, and at once when the motion
// client goes away.
//
// Single-threaded: the loop owns the backend (and the GL context, for captures) while it runs. A
// capture renders inside the loop, so the simulated clock stops for it, as it does in-process.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/backend/simple_message.h"
#include "core/backend/tcp_link.h"
#include "sim/cell/mujoco_backend.h"

namespace restock {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int motion_port = simple_message::kMotionPort;  // 0: the first of three free consecutive ports
  simple_message::ByteOrder order = simple_message::ByteOrder::kLittleEndian;
  double setpoint_timeout_s = 0.1;  // the watchdog (ours; docs/backend.md)
  int queue_depth = 100;            // points the controller buffers before it answers BUSY (2 s)
  double start_tolerance_rad = 1e-3;  // point 0 against the held set point (MotoROS checks pulses)
  bool publish_truth = true;        // SIM_STATE each cycle, for a judge in the client
};

/// What the server counted.
struct ServeStats {
  long cycles = 0;
  long overruns = 0;            // cycles that started later than their wall deadline
  double worst_overrun_s = 0;
  long points_executed = 0;
  long points_refused = 0;
  int watchdog_stops = 0;       // set points stopped arriving while the arm was streamed
  int stop_requests = 0;        // STOP_MOTION received
  int connections = 0;
};

/// The world `restock serve` serves: the scenario, loaded with its seed and tray draw resolved
/// (sim/task/scene_draw.h: the draw the client's twin resolves too), settled as an in-process run
/// settles it before its first capture. Throws RestockError for one with faults (those are injected
/// by an in-process run; a served cell takes them on its link).
std::unique_ptr<World> BuildServedWorld(Scenario scenario);

class RobotServer {
 public:
  /// Binds the three ports; borrows `backend`, which must outlive the server.
  static Expected<RobotServer> Bind(MujocoBackend& backend, const ServeOptions& options);

  /// Serves until `keep_going` returns false (asked once a cycle) or the simulation fails.
  /// `log` receives every event (connections, trajectories, the watchdog), stamped with sim time.
  Status Run(const std::function<bool()>& keep_going, const std::function<void(const std::string&)>& log = {});

  int motion_port() const { return listeners_[0].port(); }
  const ServeStats& stats() const { return stats_; }
  bool trajectory_active() const { return trajectory_active_; }

 private:
  enum Link { kMotion = 0, kState = 1, kSensor = 2 };
  using WallClock = std::chrono::steady_clock;

  RobotServer(MujocoBackend& backend, const ServeOptions& options) : backend_(&backend), options_(options) {}
  void AcceptClients();
  void ServeUntil(WallClock::time_point deadline);
  void HandleMotion(const simple_message::Message& m);
  void HandleSensor(const simple_message::Message& m);
  simple_message::MotionReply ReplyToPoint(const simple_message::JointTrajPtFull& p);
  void StopArm(const std::string& why);
  Status ExecuteCycle();
  void PublishTick();
  void Send(Link link, const simple_message::Message& m);
  void Drop(Link link, const std::string& why);
  void Log(const std::string& what);

  MujocoBackend* backend_;  // borrowed
  ServeOptions options_;
  TcpListener listeners_[3];
  MessageChannel clients_[3];
  std::function<void(const std::string&)> log_;
  ServeStats stats_;
  bool started_ = false;           // the clock runs (its client has commanded)
  bool commanded_ = false;         // a motion message or a gripper command came
  bool motion_ready_ = false;      // START_TRAJ_MODE received
  bool trajectory_active_ = false; // point 0 accepted, points flowing
  std::deque<std::vector<double>> queue_;
  std::vector<double> last_queued_;
  int32_t last_sequence_ = 0;
  float last_time_ = 0;
  WallClock::time_point last_point_wall_;
};

/// A served cell on a thread that owns its world, backend and GL context: `restock serve` inside
/// another program (the tests, `restock bench link`). Binds free loopback ports.
class ServedCell {
 public:
  /// Blocks until the ports are bound; port() is -1 (and error() says why) when that failed.
  /// `scenario` as BuildServedWorld takes it.
  ServedCell(Scenario scenario, bool with_gl, ServeOptions options = {});
  ~ServedCell();
  ServedCell(const ServedCell&) = delete;
  ServedCell& operator=(const ServedCell&) = delete;

  int port() const { return port_; }
  std::string url() const { return "remote://127.0.0.1:" + std::to_string(port_); }
  const std::string& error() const { return error_; }
  /// Ends serving and joins the thread; the stats are final after it.
  void Stop();
  ServeStats stats() const;
  std::string log() const;

 private:
  std::thread thread_;
  std::atomic<bool> stop_{false};
  int port_ = -1;
  std::string error_;
  mutable std::mutex mutex_;  // guards log_ and stats_
  std::string log_;
  ServeStats stats_;
};

}  // namespace restock
