#include "sim/cell/robot_server.h"

#include <poll.h>
#include <unistd.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <future>
#include <thread>

#include "core/backend/sensor_link.h"
#include "sim/cell/truth_snapshot.h"

namespace restock {
namespace {

namespace sm = simple_message;

constexpr int kFirstScanPort = 20000, kLastScanPort = 60000;
constexpr int32_t kInvalidGroup = 3004, kInvalidCommand = 3006;

const char* kLinkNames[3] = {"motion", "state", "sensor"};

sm::MotionReply Answer(int32_t sequence, int32_t command, int32_t result, int32_t subcode = 0) {
  sm::MotionReply r;
  r.sequence = sequence;
  r.command = command;
  r.result = result;
  r.subcode = subcode;
  return r;
}

}  // namespace

std::unique_ptr<World> BuildServedWorld(Scenario scenario) {
  const WorldPaths paths = DefaultWorldPaths();
  if (!scenario.faults.empty())
    ThrowInvalid("scenario '" + scenario.file + "': faults are injected by an in-process `restock run`; a served cell "
                 "takes faults on its link (docs/backend.md)");
  auto world = World::Build(std::move(scenario), paths);
  world->Settle(kSceneSettleS);
  return world;
}

Expected<RobotServer> RobotServer::Bind(MujocoBackend& backend, const ServeOptions& options) {
  if (!(options.setpoint_timeout_s > 0) || options.queue_depth < 1 || !(options.start_tolerance_rad > 0))
    return MakeError(ErrorCode::kInvalidArgument, "serve: the set-point timeout, queue depth and start tolerance must be positive");
  if (backend.Info().joints.size() > static_cast<size_t>(sm::kMaxJoints))
    return MakeError(ErrorCode::kInvalidArgument, "serve: the arm has " + std::to_string(backend.Info().joints.size()) +
                                                      " joints; JOINT_FEEDBACK carries " + std::to_string(sm::kMaxJoints));
  RobotServer server(backend, options);
  // Port 0: scan from a place that depends on the process, so parallel tests rarely collide.
  const int span = kLastScanPort - kFirstScanPort;
  const int first = options.motion_port == 0 ? kFirstScanPort + static_cast<int>(::getpid() * 7919L % span) : options.motion_port;
  const int tries = options.motion_port == 0 ? 200 : 1;
  Error last = MakeError(ErrorCode::kUnavailable, "serve: no ports tried");
  for (int t = 0; t < tries; ++t) {
    const int base = options.motion_port == 0 ? kFirstScanPort + (first - kFirstScanPort + 3 * t) % (span - 3) : first;
    bool all = true;
    for (int k = 0; k < 3 && all; ++k) {
      auto l = TcpListener::Listen(options.host, base + k);
      if (!l.ok()) {
        last = MakeError(l.error().code, std::string("serve: ") + kLinkNames[k] + " link: " + l.error().message);
        all = false;
      } else {
        server.listeners_[k] = std::move(l).value();
      }
    }
    if (all) return server;
  }
  return last;
}

void RobotServer::Log(const std::string& what) {
  if (!log_) return;
  std::ostringstream s;
  s << "[t=" << std::fixed << std::setprecision(2) << backend_->Now() << " s] " << what;
  log_(s.str());
}

void RobotServer::Send(Link link, const sm::Message& m) {
  if (!clients_[link].open()) return;
  if (Status s = clients_[link].Send(m); !s.ok()) Drop(link, s.error().message);
}

void RobotServer::Drop(Link link, const std::string& why) {
  if (!clients_[link].stream().open()) return;
  clients_[link].stream().Close();
  Log(std::string(kLinkNames[link]) + " client gone: " + why);
  if (link == kMotion) {
    motion_ready_ = false;
    StopArm("the motion client is gone");
  }
}

void RobotServer::StopArm(const std::string& why) {
  if (!trajectory_active_ && queue_.empty()) return;
  trajectory_active_ = false;
  queue_.clear();
  Log("arm stopped (holding its set point): " + why);
}

void RobotServer::AcceptClients() {
  for (int k = 0; k < 3; ++k) {
    auto c = listeners_[k].Accept(0);
    if (!c.ok() || !c.value()) continue;
    if (clients_[k].stream().open()) Drop(static_cast<Link>(k), "replaced by a new connection");
    const bool sensor = k == kSensor;
    clients_[k] = MessageChannel(std::move(*c.value()), sensor ? sensor_link::kOrder : options_.order,
                                 sensor ? sensor_link::kMaxLength : 4096, std::string(kLinkNames[k]) + " client");
    ++stats_.connections;
    Log(std::string(kLinkNames[k]) + " client connected");
  }
}

// ---- requests ----

sm::MotionReply RobotServer::ReplyToPoint(const sm::JointTrajPtFull& p) {
  const BackendInfo& info = backend_->Info();
  const int32_t type = sm::kJointTrajPtFull;
  if (!motion_ready_) return Answer(p.sequence, type, sm::kResultNotReady, sm::kNotReadyNotStarted);
  if (p.robot_id != 0) return Answer(p.sequence, type, sm::kResultInvalid, kInvalidGroup);
  const int32_t needed = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
  if ((p.valid_fields & needed) != needed) return Answer(p.sequence, type, sm::kResultInvalid, sm::kInvalidDataInsufficient);
  JointCommand q;
  for (size_t i = 0; i < info.joints.size(); ++i) q.position_rad.push_back(p.positions[i]);
  if (p.sequence == 0) {
    // A new trajectory starts at the command position, as MotoROS checks: where the arm is held, or
    // where the points still queued leave it.
    if (!trajectory_active_ && queue_.empty()) last_queued_ = backend_->setpoint();
    for (size_t i = 0; i < last_queued_.size(); ++i)
      if (std::fabs(q.position_rad[i] - last_queued_[i]) > options_.start_tolerance_rad) {
        Log("point 0 refused: joint " + info.joints[i].name + " at " + std::to_string(q.position_rad[i]) +
            " rad, the command position is " + std::to_string(last_queued_[i]));
        return Answer(0, type, sm::kResultInvalid, sm::kInvalidDataStartPos);
      }
    trajectory_active_ = true;
    last_sequence_ = 0;
    last_time_ = p.time;
    last_point_wall_ = WallClock::now();
    return Answer(0, type, sm::kResultSuccess);
  }
  if (!trajectory_active_ || p.sequence != last_sequence_ + 1)
    return Answer(p.sequence, type, sm::kResultInvalid, sm::kInvalidSequence);
  if (!(p.time > last_time_)) return Answer(p.sequence, type, sm::kResultInvalid, sm::kInvalidDataTime);
  // The controller protects itself with the same check the client makes before sending.
  if (Status s = ValidateJointCommand(info, q, &last_queued_); !s.ok()) {
    Log("point " + std::to_string(p.sequence) + " refused: " + s.error().message);
    // Without the previous point only positions are checked: if they pass, the speed was the fault.
    const bool position = !ValidateJointCommand(info, q, nullptr).ok();
    return Answer(p.sequence, type, sm::kResultInvalid, position ? sm::kInvalidDataPosition : sm::kInvalidDataSpeed);
  }
  if (static_cast<int>(queue_.size()) >= options_.queue_depth) return Answer(p.sequence, type, sm::kResultBusy);
  queue_.push_back(q.position_rad);
  last_queued_ = q.position_rad;
  last_sequence_ = p.sequence;
  last_time_ = p.time;
  last_point_wall_ = WallClock::now();
  return Answer(p.sequence, type, sm::kResultSuccess);
}

void RobotServer::HandleMotion(const sm::Message& m) {
  commanded_ = true;
  if (m.type == sm::kJointTrajPtFull) {
    auto p = sm::DecodeJointTrajPtFull(m, options_.order);
    if (!p.ok()) return Drop(kMotion, p.error().message);
    const sm::MotionReply r = ReplyToPoint(p.value());
    if (r.result != sm::kResultSuccess && r.result != sm::kResultBusy) ++stats_.points_refused;
    return Send(kMotion, sm::Encode(r, options_.order));
  }
  if (m.type != sm::kMotoMotionCtrl) return Drop(kMotion, "unexpected " + sm::MsgTypeName(m.type));
  auto c = sm::DecodeMotionCtrl(m, options_.order);
  if (!c.ok()) return Drop(kMotion, c.error().message);
  const sm::MotionCtrl& ctrl = c.value();
  sm::MotionReply r = Answer(ctrl.sequence, ctrl.command, sm::kResultSuccess);
  switch (ctrl.command) {
    case sm::kCheckMotionReady:
      r.result = motion_ready_ ? sm::kResultSuccess : sm::kResultFailure;  // TRUE, FALSE
      break;
    case sm::kCheckQueueCount:
      r.data[0] = static_cast<float>(queue_.size());
      break;
    case sm::kStartTrajMode:
      if (!motion_ready_) Log("trajectory mode on");
      motion_ready_ = true;
      break;
    case sm::kStopTrajMode:
      if (!queue_.empty()) {
        r.result = sm::kResultFailure;
      } else {
        motion_ready_ = false;
        trajectory_active_ = false;
        Log("trajectory mode off");
      }
      break;
    case sm::kStopMotion:
      ++stats_.stop_requests;
      Log("STOP_MOTION received");
      StopArm("STOP_MOTION");
      break;
    case sm::kStartServos:
    case sm::kStopServos:
    case sm::kResetAlarm:
      break;  // the simulated servos are always on and never alarm
    case sm::kDisconnect:
      Send(kMotion, sm::Encode(r, options_.order));
      return Drop(kMotion, "DISCONNECT");
    default:
      r.result = sm::kResultInvalid;
      r.subcode = kInvalidCommand;
  }
  Send(kMotion, sm::Encode(r, options_.order));
}

void RobotServer::HandleSensor(const sm::Message& m) {
  if (m.type == sensor_link::kHello) {
    auto h = sensor_link::DecodeHello(m);
    if (!h.ok()) return Drop(kSensor, h.error().message);
    if (h.value().major != sensor_link::kVersionMajor)
      Log("sensor client speaks version " + std::to_string(h.value().major) + "; answering with ours");
    sensor_link::HelloReply reply;
    reply.info = backend_->Info();
    return Send(kSensor, sensor_link::Encode(reply));
  }
  if (m.type == sensor_link::kGripperCommand) {
    auto g = sensor_link::DecodeGripperCommand(m);
    if (!g.ok()) return Drop(kSensor, g.error().message);
    commanded_ = true;
    if (Status s = backend_->SendGripperCommand(g.value()); !s.ok()) Log("gripper command refused: " + s.error().message);
    return;
  }
  if (m.type == sensor_link::kCaptureRequest) {
    auto q = sensor_link::DecodeCaptureRequest(m);
    if (!q.ok()) return Drop(kSensor, q.error().message);
    sensor_link::CaptureReply reply;
    reply.sequence = q.value().sequence;
    auto frame = backend_->CaptureDepth(q.value().camera);
    if (frame.ok()) {
      reply.frame = std::move(frame).value();
    } else {
      reply.ok = false;
      reply.error = frame.error().message;
    }
    return Send(kSensor, sensor_link::Encode(reply));
  }
  Drop(kSensor, "unexpected message type " + std::to_string(m.type));
}

void RobotServer::ServeUntil(WallClock::time_point deadline) {
  for (;;) {
    AcceptClients();
    pollfd fds[6];
    int n = 0;
    Link links[3];
    for (int k = 0; k < 3; ++k)
      if (clients_[k].open()) {
        links[n] = static_cast<Link>(k);
        fds[n++] = {clients_[k].stream().fd(), POLLIN, 0};
      }
    for (int k = 0; k < 3; ++k) fds[n + k] = {listeners_[k].fd(), POLLIN, 0};
    // Late or not, what has arrived is read before the cycle runs: a stalled server must not take
    // points waiting in its socket for missing ones.
    const double left = std::chrono::duration<double>(deadline - WallClock::now()).count();
    const int ready = ::poll(fds, static_cast<nfds_t>(n + 3), left > 0 ? static_cast<int>(std::ceil(left * 1000)) : 0);
    for (int i = 0; i < n; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const Link link = links[i];
      auto m = clients_[link].Receive(0);
      while (m.ok() && m.value() && clients_[link].open()) {
        if (link == kMotion) HandleMotion(*m.value());
        else if (link == kSensor) HandleSensor(*m.value());
        m = clients_[link].Buffered();
      }
      if (!m.ok()) Drop(link, m.error().message);
    }
    if (left <= 0 && ready <= 0) return;
    if (left <= 0) continue;  // drain until nothing more is waiting
  }
}

// ---- the cycle ----

Status RobotServer::ExecuteCycle() {
  const double quiet = std::chrono::duration<double>(WallClock::now() - last_point_wall_).count();
  if (trajectory_active_ && queue_.empty() && quiet > options_.setpoint_timeout_s) {
    ++stats_.watchdog_stops;
    std::ostringstream why;
    why << "watchdog: no set point for " << std::fixed << std::setprecision(0) << 1000 * quiet << " ms";
    StopArm(why.str());
  }
  if (!queue_.empty()) {
    if (Status s = backend_->SendJointCommand({queue_.front()}); !s.ok()) {
      StopArm("the simulator refused a queued point: " + s.error().message);
    } else {
      ++stats_.points_executed;
    }
    if (!queue_.empty()) queue_.pop_front();
  }
  auto t = backend_->WaitForNextCycle();
  if (!t.ok()) return t.error();
  ++stats_.cycles;
  return Status::Ok();
}

void RobotServer::PublishTick() {
  const BackendInfo& info = backend_->Info();
  auto js = backend_->ReadJointState();
  if (js.ok()) {
    sm::JointFeedback f;
    f.valid_fields = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
    f.time = static_cast<float>(js.value().stamp_s);
    for (size_t i = 0; i < info.joints.size(); ++i) {
      f.positions[i] = static_cast<float>(js.value().position_rad[i]);
      f.velocities[i] = static_cast<float>(js.value().velocity_rad_s[i]);
    }
    Send(kState, sm::Encode(f, options_.order));
    sm::RobotStatus status{1, 0, 0, 0, !queue_.empty() ? 1 : 0, 2, 1};
    Send(kState, sm::Encode(status, options_.order));
  }
  if (!clients_[kSensor].open()) return;
  auto g = backend_->ReadGripper();
  auto p = backend_->ReadProximity();
  if (g.ok()) Send(kSensor, sensor_link::Encode(g.value()));
  if (p.ok()) Send(kSensor, sensor_link::Encode(p.value()));
  if (options_.publish_truth) Send(kSensor, sensor_link::Encode(sensor_link::SimState{backend_->Now(), EncodeTruth(backend_->world())}));
}

Status RobotServer::Run(const std::function<bool()>& keep_going, const std::function<void(const std::string&)>& log) {
  log_ = log;
  const auto period = std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(backend_->Info().command_period_s));
  Log("serving on " + options_.host + ":" + std::to_string(motion_port()) + "-" + std::to_string(motion_port() + 2));
  auto deadline = WallClock::now() + period;
  PublishTick();
  while (keep_going()) {
    ServeUntil(deadline);
    // The cell's clock waits at the scenario's first instant until its client first commands the
    // arm or the gripper, as an in-process run's does: until then every capture sees that instant,
    // and the same tick goes out each cycle so that the link stays alive.
    if (!started_) {
      const bool linked = clients_[kMotion].open() && clients_[kState].open() && clients_[kSensor].open();
      if (linked) PublishTick();
      started_ = linked && commanded_;
      if (started_) Log("first command: the clock runs from the next cycle");
      deadline = WallClock::now() + period;
      continue;
    }
    // A cycle that starts late (a capture rendered, the machine was busy) is counted, and one late
    // by more than a period does not try to catch up.
    const double late = std::chrono::duration<double>(WallClock::now() - deadline).count();
    if (late > 0.25 * backend_->Info().command_period_s) {
      ++stats_.overruns;
      stats_.worst_overrun_s = std::max(stats_.worst_overrun_s, late);
    }
    if (Status s = ExecuteCycle(); !s.ok()) {
      Log("simulation stopped: " + s.error().message);
      return s;
    }
    PublishTick();
    deadline = late > backend_->Info().command_period_s ? WallClock::now() + period : deadline + period;
  }
  Log("served " + std::to_string(stats_.cycles) + " cycles");
  return Status::Ok();
}

// ---- a served cell on its own thread ----

ServedCell::ServedCell(Scenario scenario, bool with_gl, ServeOptions options) {
  std::promise<int> bound;
  auto port = bound.get_future();
  options.motion_port = 0;
  thread_ = std::thread([this, scenario = std::move(scenario), with_gl, options, &bound]() mutable {
    std::unique_ptr<GlContext> gl;
    std::unique_ptr<MujocoBackend> backend;
    try {
      gl = with_gl ? std::make_unique<GlContext>() : nullptr;
      backend = std::make_unique<MujocoBackend>(BuildServedWorld(std::move(scenario)), gl.get());
    } catch (const RestockError& e) {
      error_ = e.what();
      bound.set_value(-1);
      return;
    }
    auto server = RobotServer::Bind(*backend, options);
    if (!server.ok()) {
      error_ = server.error().message;
      bound.set_value(-1);
      return;
    }
    bound.set_value(server.value().motion_port());
    const Status s = server.value().Run([this] { return !stop_; }, [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex_);
      log_ += line + "\n";
    });
    std::lock_guard<std::mutex> lock(mutex_);
    stats_ = server.value().stats();
    if (!s.ok()) log_ += "stopped: " + s.error().message + "\n";
  });
  port_ = port.get();
}

ServedCell::~ServedCell() { Stop(); }

void ServedCell::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

ServeStats ServedCell::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::string ServedCell::log() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return log_;
}

}  // namespace restock
