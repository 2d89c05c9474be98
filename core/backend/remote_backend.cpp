#include "core/backend/remote_backend.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace restock {
namespace {

namespace sm = simple_message;

constexpr size_t kHistory = 16;              // cycles of each stream kept for matching stamps
constexpr size_t kMaxUnacknowledged = 250;   // 5 s of points without a reply: the controller is gone
constexpr double kMonitorPollS = 0.002;
constexpr int32_t kMonitorStopSequence = -1; // the monitor's STOP_MOTION, apart from the client's

std::string Ms(double seconds) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 1000 * seconds << " ms";
  return s.str();
}

// The float32 the wire carries for q, moved one ulp inwards when rounding crossed a limit.
float WireAngle(double q, const JointInfo& j) {
  float f = static_cast<float>(q);
  if (f > j.upper_rad) f = std::nextafter(f, -INFINITY);
  if (f < j.lower_rad) f = std::nextafter(f, INFINITY);
  return f;
}

template <typename T>
void Keep(std::deque<T>& q, T value) {
  q.push_back(std::move(value));
  while (q.size() > kHistory) q.pop_front();
}

// The reading nearest `time_s` within half a cycle, or null.
template <typename T>
const T* Nearest(const std::deque<T>& q, double time_s, double half_period_s) {
  const T* best = nullptr;
  for (const T& r : q)
    if (std::fabs(r.stamp_s - time_s) <= half_period_s && (!best || std::fabs(r.stamp_s - time_s) < std::fabs(best->stamp_s - time_s)))
      best = &r;
  return best;
}

}  // namespace

namespace {

// "HOST:PORT" of `url` into host and port; `top` is the highest port allowed.
Status ParseHostPort(const std::string& url, const std::string& part, int top, std::string& host, int& port) {
  const size_t colon = part.rfind(':');
  if (colon == std::string::npos || colon == 0)
    return MakeError(ErrorCode::kInvalidArgument, "backend '" + url + "' has no HOST:PORT in '" + part + "'");
  const std::string digits = part.substr(colon + 1);
  if (digits.empty() || digits.size() > 5 || !std::all_of(digits.begin(), digits.end(), ::isdigit) ||
      std::stoi(digits) < 1 || std::stoi(digits) > top)
    return MakeError(ErrorCode::kInvalidArgument, "backend '" + url + "': port '" + digits + "' is not in 1.." +
                                                      std::to_string(top) +
                                                      (top < 65535 ? " (the state and sensor links use the next two)" : ""));
  host = part.substr(0, colon);
  port = std::stoi(digits);
  return Status::Ok();
}

}  // namespace

Expected<RemoteOptions> ParseRemoteUrl(const std::string& url) {
  const std::string scheme = "remote://", sensors = "?sensors=";
  if (url.rfind(scheme, 0) != 0)
    return MakeError(ErrorCode::kInvalidArgument, "backend '" + url + "' is not 'sim' or 'remote://HOST:PORT[?sensors=HOST:PORT]'");
  std::string rest = url.substr(scheme.size());
  RemoteOptions o;
  if (const size_t q = rest.find('?'); q != std::string::npos) {
    if (rest.compare(q, sensors.size(), sensors) != 0)
      return MakeError(ErrorCode::kInvalidArgument, "backend '" + url + "': the only query is '?sensors=HOST:PORT'");
    if (Status s = ParseHostPort(url, rest.substr(q + sensors.size()), 65535, o.sensor_host, o.sensor_port); !s.ok())
      return s.error();
    rest.resize(q);
  }
  if (rest.empty()) return MakeError(ErrorCode::kInvalidArgument, "backend '" + url + "' has no HOST:PORT after 'remote://'");
  if (Status s = ParseHostPort(url, rest, 65533, o.host, o.motion_port); !s.ok()) return s.error();
  return o;
}

// ---- connecting ----

RemoteBackend::RemoteBackend(const RemoteOptions& options) : options_(options) {}

Expected<std::unique_ptr<RemoteBackend>> RemoteBackend::Connect(const RemoteOptions& options) {
  if (!(options.link_timeout_s > 0) || !(options.reply_timeout_s > 0) || !(options.capture_timeout_s > 0) ||
      !(options.connect_timeout_s > 0) || !(options.resume_gap_s > 0))
    return MakeError(ErrorCode::kInvalidArgument, "remote backend: every timeout must be positive");
  std::unique_ptr<RemoteBackend> backend(new RemoteBackend(options));
  if (Status s = backend->Open(); !s.ok()) return s.error();
  return backend;
}

Status RemoteBackend::Open() {
  // The sensor bridge is on the controller's host, next port but one, unless told otherwise.
  const std::string hosts[3] = {options_.host, options_.host, options_.sensor_host.empty() ? options_.host : options_.sensor_host};
  const int ports[3] = {options_.motion_port, options_.motion_port + 1,
                        options_.sensor_port > 0 ? options_.sensor_port : options_.motion_port + 2};
  const char* names[3] = {"motion link", "state link", "sensor link"};
  std::vector<TcpStream> streams;
  std::string labels[3];
  for (int k = 0; k < 3; ++k) {
    auto s = TcpStream::Connect(hosts[k], ports[k], options_.connect_timeout_s);
    if (!s.ok()) return MakeError(s.error().code, std::string(names[k]) + ": " + s.error().message);
    streams.push_back(std::move(s).value());
    labels[k] = std::string(names[k]) + " " + hosts[k] + ":" + std::to_string(ports[k]);
  }
  motion_ = MessageChannel(std::move(streams[0]), options_.order, 4096, labels[0]);
  state_ = MessageChannel(std::move(streams[1]), options_.order, 4096, labels[1]);
  sensor_ = MessageChannel(std::move(streams[2]), sensor_link::kOrder, sensor_link::kMaxLength, labels[2]);
  // The cell's description comes first on the sensor link.
  if (Status s = sensor_.Send(sensor_link::Encode(sensor_link::Hello{})); !s.ok()) return s;
  std::optional<sm::Message> reply;
  const auto deadline = WallClock::now() + std::chrono::duration<double>(options_.connect_timeout_s);
  while (!reply && WallClock::now() < deadline) {
    auto m = sensor_.Receive(options_.reply_timeout_s);
    if (!m.ok()) return m.error();
    if (!m.value()) continue;
    if (m.value()->type == sensor_link::kHello) {
      reply = m.value();
    } else {
      std::lock_guard<std::mutex> lock(mutex_);  // a topic that came first is kept, as the monitor would
      Handle(sensor_, *m.value());
    }
  }
  if (!reply) return MakeError(ErrorCode::kTimeout, sensor_.name() + ": no HELLO reply within " + std::to_string(options_.connect_timeout_s) + " s");
  auto hello = sensor_link::DecodeHelloReply(*reply);
  if (!hello.ok()) return MakeError(hello.error().code, sensor_.name() + ": " + hello.error().message);
  info_ = hello.value().info;
  if (info_.joints.empty() || info_.joints.size() > static_cast<size_t>(sm::kMaxJoints) || !(info_.command_period_s > 0))
    return MakeError(ErrorCode::kParseError, sensor_.name() + ": the cell describes " + std::to_string(info_.joints.size()) +
                                                 " joints (1.." + std::to_string(sm::kMaxJoints) + " fit JOINT_FEEDBACK) and a cycle of " +
                                                 std::to_string(info_.command_period_s) + " s");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_feedback_ = WallClock::now();
    stop_monitor_ = false;
    Log("connected to " + labels[0] + ", " + labels[1] + ", " + labels[2] + " (" +
        std::to_string(info_.joints.size()) + " joints, " + std::to_string(info_.cameras.size()) + " cameras, cycle " +
        Ms(info_.command_period_s) + ")");
  }
  monitor_ = std::thread([this] { Monitor(); });
  // The first whole tick, so that every Read* has one.
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_until(lock, deadline, [&] { return lost_ || newest_.stamp_s >= 0; });
  if (lost_) return Lost();
  if (newest_.stamp_s < 0) return MakeError(ErrorCode::kTimeout, state_.name() + ": no whole tick (feedback and sensors) within " + std::to_string(options_.connect_timeout_s) + " s");
  current_ = newest_;
  current_taken_ = WallClock::now();
  return Status::Ok();
}

void RemoteBackend::CloseLinks() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_monitor_ = true;
  }
  if (monitor_.joinable()) monitor_.join();
  for (MessageChannel* c : {&motion_, &state_, &sensor_}) c->stream().Close();
}

RemoteBackend::~RemoteBackend() {
  bool lost;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lost = lost_;
  }
  // Leave trajectory mode as a driver does on shutdown; the controller holds the arm either way.
  if (!lost && trajectory_active_) {
    sm::MotionCtrl c;
    c.robot_id = options_.robot_id;
    c.sequence = ++ctrl_sequence_;
    c.command = sm::kStopTrajMode;
    (void)SendOn(motion_, sm::Encode(c, options_.order));
  }
  CloseLinks();
}

Status RemoteBackend::Reconnect(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Log("reconnecting, by the caller's decision: " + why);
  }
  CloseLinks();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    feedback_.clear();
    grippers_.clear();
    proximities_.clear();
    sim_states_.clear();
    newest_ = Tick{};
    ctrl_replies_.clear();
    captures_.clear();
    unacknowledged_.clear();
    point_sent_wall_.clear();
    acknowledged_point_.clear();
    capture_pending_ = false;
    lost_ = false;
    lost_why_.clear();
  }
  current_ = Tick{};
  trajectory_active_ = false;
  last_point_.clear();
  return Open();
}

// ---- the monitor thread ----

void RemoteBackend::Monitor() {
  MessageChannel* channels[3] = {&state_, &sensor_, &motion_};
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_monitor_) return;
    }
    pollfd fds[3];
    for (int k = 0; k < 3; ++k) fds[k] = {channels[k]->stream().fd(), POLLIN, 0};
    ::poll(fds, 3, static_cast<int>(kMonitorPollS * 1000));
    for (int k = 0; k < 3; ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      // Read what arrived, then every whole message it completed.
      auto m = channels[k]->Receive(0);
      while (m.ok() && m.value()) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          Handle(*channels[k], *m.value());
        }
        m = channels[k]->Buffered();
      }
      if (!m.ok()) {
        std::lock_guard<std::mutex> lock(mutex_);
        DeclareLost(m.error().message);
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const double quiet = WallSince(last_feedback_);
    const double allowed = capture_pending_ ? options_.capture_timeout_s : options_.link_timeout_s;
    if (!lost_ && quiet > allowed) DeclareLost(state_.name() + ": no joint feedback for " + Ms(quiet));
  }
}

void RemoteBackend::Handle(MessageChannel& channel, const sm::Message& m) {
  if (&channel == &state_) {
    if (m.type == sm::kJointFeedback) {
      auto f = sm::DecodeJointFeedback(m, options_.order);
      if (!f.ok()) return DeclareLost(state_.name() + ": " + f.error().message);
      Keep(feedback_, f.value());
      last_feedback_ = WallClock::now();
      CompleteTick();
    } else if (m.type == sm::kRobotStatus) {
      auto s = sm::DecodeRobotStatus(m, options_.order);
      if (s.ok() && (s.value().e_stopped == 1 || s.value().in_error == 1))
        Log("controller reports " + std::string(s.value().e_stopped == 1 ? "an emergency stop" : "an error") +
            " (error code " + std::to_string(s.value().error_code) + ")");
    }
  } else if (&channel == &sensor_) {
    if (m.type == sensor_link::kGripperState) {
      auto g = sensor_link::DecodeGripperState(m);
      if (!g.ok()) return DeclareLost(sensor_.name() + ": " + g.error().message);
      Keep(grippers_, g.value());
      CompleteTick();
    } else if (m.type == sensor_link::kProximity) {
      auto p = sensor_link::DecodeProximity(m);
      if (!p.ok()) return DeclareLost(sensor_.name() + ": " + p.error().message);
      Keep(proximities_, p.value());
      CompleteTick();
    } else if (m.type == sensor_link::kSimState) {
      auto st = sensor_link::DecodeSimState(m);
      if (!st.ok()) return DeclareLost(sensor_.name() + ": " + st.error().message);
      Keep(sim_states_, std::move(st).value());
    } else if (m.type == sensor_link::kDepthFrame) {
      auto c = sensor_link::DecodeCaptureReply(m);
      if (!c.ok()) return DeclareLost(sensor_.name() + ": " + c.error().message);
      captures_[c.value().sequence] = std::move(c).value();
    }
  } else if (m.type == sm::kMotoMotionReply) {
    auto r = sm::DecodeMotionReply(m, options_.order);
    if (!r.ok()) return DeclareLost(motion_.name() + ": " + r.error().message);
    const sm::MotionReply& reply = r.value();
    if (reply.command == sm::kJointTrajPtFull) {
      auto it = unacknowledged_.find(reply.sequence);
      if (it == unacknowledged_.end()) return;
      if (reply.result == sm::kResultBusy) {
        ++stats_.busy_replies;
        ++stats_.points_sent;
        if (!SendOn(motion_, sm::Encode(it->second, options_.order)).ok()) DeclareLost(motion_.name() + ": resend failed");
        return;
      }
      if (reply.result == sm::kResultSuccess) {
        acknowledged_point_.assign(it->second.positions.begin(), it->second.positions.begin() + info_.joints.size());
        KeepRoundTrip(reply.sequence);
      } else {
        ++stats_.refused_points;
        point_refused_ = true;
        Log("controller refused point " + std::to_string(reply.sequence) + ": " + sm::MotionResultName(reply.result) +
            " (subcode " + std::to_string(reply.subcode) + ")");
      }
      unacknowledged_.erase(it);
      point_sent_wall_.erase(reply.sequence);
    } else {
      ctrl_replies_[reply.sequence] = reply;  // the control thread waits for it
    }
  }
  changed_.notify_all();
}

void RemoteBackend::CompleteTick() {
  if (feedback_.empty()) return;
  const sm::JointFeedback& f = feedback_.back();
  if (newest_.stamp_s >= 0 && static_cast<float>(newest_.stamp_s) >= f.time) return;
  const double half = info_.command_period_s / 2;
  const GripperReading* g = Nearest(grippers_, f.time, half);
  const ProximityReading* p = Nearest(proximities_, f.time, half);
  if (!g || !p) return;
  Tick t;
  t.stamp_s = g->stamp_s;  // the full-precision stamp of the same clock
  t.joints.stamp_s = g->stamp_s;
  const size_t n = info_.joints.size();
  t.joints.position_rad.assign(f.positions.begin(), f.positions.begin() + n);
  t.joints.velocity_rad_s.assign(f.velocities.begin(), f.velocities.begin() + n);
  t.gripper = *g;
  t.proximity = *p;
  newest_ = std::move(t);
  ++stats_.ticks;
  changed_.notify_all();
}

void RemoteBackend::DeclareLost(const std::string& why) {
  if (lost_) return;
  lost_ = true;
  lost_why_ = why;
  stats_.loss_detected_wall_s = WallSince(started_);
  stats_.last_feedback_wall_s = std::chrono::duration<double>(last_feedback_ - started_).count();
  Log("link lost: " + why);
  // Stop the arm now, if the motion link still carries a message.
  sm::MotionCtrl stop;
  stop.robot_id = options_.robot_id;
  stop.sequence = kMonitorStopSequence;
  stop.command = sm::kStopMotion;
  if (SendOn(motion_, sm::Encode(stop, options_.order)).ok()) {
    stats_.stop_sent_wall_s = WallSince(started_);
    Log("STOP_MOTION sent " + Ms(stats_.stop_sent_wall_s - stats_.last_feedback_wall_s) + " after the last feedback");
  } else {
    Log("STOP_MOTION could not be sent: the controller stops the arm on its own timeout");
  }
  changed_.notify_all();
}

void RemoteBackend::Log(const std::string& what) {
  events_.push_back({WallSince(started_), what});
  if (sink_) sink_(events_.back());
}

Status RemoteBackend::SendOn(MessageChannel& channel, const sm::Message& m) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  return channel.Send(m);
}

Error RemoteBackend::Lost() const { return MakeError(ErrorCode::kLinkLost, "remote backend: link lost (" + lost_why_ + ")"); }

double RemoteBackend::WallSince(WallClock::time_point t) const { return std::chrono::duration<double>(WallClock::now() - t).count(); }

// ---- the control thread ----

bool RemoteBackend::link_lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

std::vector<LinkEvent> RemoteBackend::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

LinkStats RemoteBackend::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void RemoteBackend::set_event_sink(std::function<void(const LinkEvent&)> sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sink_ = std::move(sink);
}

std::optional<std::vector<uint8_t>> RemoteBackend::SimulatorState(double stamp_s, double wait_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  const double half = info_.command_period_s / 2;
  changed_.wait_for(lock, std::chrono::duration<double>(wait_s), [&] { return lost_ || Nearest(sim_states_, stamp_s, half); });
  const sensor_link::SimState* s = Nearest(sim_states_, stamp_s, half);
  if (!s) return std::nullopt;
  return s->bytes;
}

double RemoteBackend::Now() const { return current_.stamp_s; }

double RemoteBackend::CommandDelayS() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const double period = info_.command_period_s;
  if (point_round_trips_s_.empty()) return period;
  const auto [shortest, longest] = std::minmax_element(point_round_trips_s_.begin(), point_round_trips_s_.end());
  // A point late by the round trips' spread leaves that much backlog in the controller's queue.
  return period * (1 + std::ceil((2 * *longest - *shortest) / period));
}

void RemoteBackend::KeepRoundTrip(int32_t sequence) {
  auto sent = point_sent_wall_.find(sequence);
  if (sent == point_sent_wall_.end()) return;
  const double rtt = std::chrono::duration<double>(WallClock::now() - sent->second).count();
  stats_.max_point_round_trip_s = std::max(stats_.max_point_round_trip_s, rtt);
  point_round_trips_s_.push_back(rtt);
  // One second of points at the cycle rate.
  const size_t keep = static_cast<size_t>(std::lround(1.0 / info_.command_period_s));
  while (point_round_trips_s_.size() > keep) point_round_trips_s_.pop_front();
}

void RemoteBackend::RefreshIfStale() {
  // Within a cycle every read sees one tick; after a pause (planning) the newest one.
  if (WallSince(current_taken_) <= 1.5 * info_.command_period_s) return;
  std::lock_guard<std::mutex> lock(mutex_);
  current_ = newest_;
  current_taken_ = WallClock::now();
}

template <typename T>
Expected<T> RemoteBackend::ReadTick(T Tick::*reading) {
  if (Status link = CheckLink(); !link.ok()) return link.error();
  RefreshIfStale();
  return current_.*reading;
}

Expected<JointState> RemoteBackend::ReadJointState() { return ReadTick(&Tick::joints); }
Expected<ProximityReading> RemoteBackend::ReadProximity() { return ReadTick(&Tick::proximity); }
Expected<GripperReading> RemoteBackend::ReadGripper() { return ReadTick(&Tick::gripper); }

Expected<double> RemoteBackend::WaitForNextCycle() {
  std::unique_lock<std::mutex> lock(mutex_);
  const double previous = current_.stamp_s;
  const auto timeout = std::chrono::duration<double>(2 * options_.link_timeout_s + info_.command_period_s);
  changed_.wait_for(lock, timeout, [&] { return lost_ || newest_.stamp_s > previous; });
  if (lost_) return Lost();
  if (!(newest_.stamp_s > previous))
    return MakeError(ErrorCode::kTimeout, "remote backend: no new tick within " + Ms(timeout.count()));
  const long steps = std::lround((newest_.stamp_s - previous) / info_.command_period_s);
  if (steps > 1) stats_.skipped_ticks += static_cast<int>(steps - 1);
  current_ = newest_;
  current_taken_ = WallClock::now();
  return current_.stamp_s;
}

Status RemoteBackend::SendOrLose(MessageChannel& channel, const sm::Message& m) {
  if (Status s = SendOn(channel, m); !s.ok()) {
    std::lock_guard<std::mutex> lock(mutex_);
    DeclareLost(s.error().message);
    return Lost();
  }
  return Status::Ok();
}

Status RemoteBackend::CheckLink() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (lost_) return Lost();
  return Status::Ok();
}

Expected<sm::MotionReply> RemoteBackend::AwaitSuccess(int32_t key, const std::string& what) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, std::chrono::duration<double>(options_.reply_timeout_s), [&] { return lost_ || ctrl_replies_.count(key); });
  if (lost_) return Lost();
  auto it = ctrl_replies_.find(key);
  if (it == ctrl_replies_.end())
    return MakeError(ErrorCode::kTimeout, motion_.name() + ": no reply to " + what + " within " + Ms(options_.reply_timeout_s));
  const sm::MotionReply reply = it->second;
  ctrl_replies_.erase(it);
  if (reply.result != sm::kResultSuccess)
    return MakeError(ErrorCode::kUnavailable, motion_.name() + ": the controller refused " + what + ": " +
                                                  sm::MotionResultName(reply.result) + " (subcode " + std::to_string(reply.subcode) + ")");
  return reply;
}

Status RemoteBackend::StartTrajectory() {
  sm::MotionCtrl start;
  start.robot_id = options_.robot_id;
  start.sequence = ++ctrl_sequence_;
  start.command = sm::kStartTrajMode;
  if (Status s = SendOrLose(motion_, sm::Encode(start, options_.order)); !s.ok()) return s;
  if (auto r = AwaitSuccess(start.sequence, "START_TRAJ_MODE"); !r.ok()) return r.error();
  // Point 0 is where the controller holds the arm: the last set point, or the measured joints. It
  // goes out with the points after it, not a round trip ahead: a refusal comes back as theirs do.
  if (last_point_.empty())
    for (double q : current_.joints.position_rad) last_point_.push_back(static_cast<float>(q));
  sm::JointTrajPtFull p;
  p.robot_id = options_.robot_id;
  p.sequence = 0;
  p.valid_fields = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
  std::copy(last_point_.begin(), last_point_.end(), p.positions.begin());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    unacknowledged_[0] = p;
    point_sent_wall_[0] = WallClock::now();
    ++stats_.points_sent;
  }
  if (Status s = SendOrLose(motion_, sm::Encode(p, options_.order)); !s.ok()) return s;
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.trajectories;
  Log("trajectory " + std::to_string(stats_.trajectories) + " started");
  trajectory_active_ = true;
  point_sequence_ = 0;
  return Status::Ok();
}

Status RemoteBackend::SendPoint(const std::vector<float>& q) {
  sm::JointTrajPtFull p;
  p.robot_id = options_.robot_id;
  p.sequence = ++point_sequence_;
  p.valid_fields = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
  const double period = info_.command_period_s;
  p.time = static_cast<float>(p.sequence * period);
  for (size_t i = 0; i < q.size(); ++i) {
    p.positions[i] = q[i];
    p.velocities[i] = static_cast<float>((static_cast<double>(q[i]) - last_point_[i]) / period);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (unacknowledged_.size() >= kMaxUnacknowledged)
      return MakeError(ErrorCode::kTimeout, motion_.name() + ": the controller has not acknowledged the last " +
                                                std::to_string(unacknowledged_.size()) + " points");
    unacknowledged_[p.sequence] = p;
    point_sent_wall_[p.sequence] = WallClock::now();
    ++stats_.points_sent;
  }
  if (Status s = SendOrLose(motion_, sm::Encode(p, options_.order)); !s.ok()) return s;
  last_point_ = q;
  last_point_wall_ = WallClock::now();
  return Status::Ok();
}

Status RemoteBackend::SendJointCommand(const JointCommand& command) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lost_) return Lost();
    // A refused point (the controller left trajectory mode) means the next one starts anew, from
    // the last point the controller took.
    if (point_refused_) {
      trajectory_active_ = false;
      last_point_ = acknowledged_point_;
    }
    point_refused_ = false;
  }
  const size_t n = info_.joints.size();
  if (command.position_rad.size() != n) return ValidateJointCommand(info_, command, nullptr);
  // Check exactly what goes on the wire: the float32 values, against the set point the controller holds.
  std::vector<float> wire(n);
  JointCommand as_sent;
  for (size_t i = 0; i < n; ++i) {
    wire[i] = WireAngle(command.position_rad[i], info_.joints[i]);
    as_sent.position_rad.push_back(wire[i]);
  }
  std::vector<double> held;
  if (!last_point_.empty()) held.assign(last_point_.begin(), last_point_.end());
  else held = current_.joints.position_rad;
  if (Status s = ValidateJointCommand(info_, as_sent, &held); !s.ok()) return s;
  const double gap = std::chrono::duration<double>(WallClock::now() - last_point_wall_).count();
  if (!trajectory_active_ || gap > options_.resume_gap_s) {
    if (trajectory_active_) {
      std::lock_guard<std::mutex> lock(mutex_);
      Log("no set point for " + Ms(gap) + ": a new trajectory");
    }
    if (Status s = StartTrajectory(); !s.ok()) return s;
  }
  return SendPoint(wire);
}

Status RemoteBackend::SendGripperCommand(const GripperCommand& command) {
  if (Status link = CheckLink(); !link.ok()) return link.error();
  if (Status s = ValidateGripperCommand(info_, command); !s.ok()) return s;
  return SendOrLose(sensor_, sensor_link::Encode(command, current_.stamp_s));
}

Expected<DepthFrame> RemoteBackend::CaptureDepth(const std::string& camera) {
  if (Status link = CheckLink(); !link.ok()) return link.error();
  std::string names;
  bool known = false;
  for (const CameraInfo& c : info_.cameras) {
    names += (names.empty() ? "" : ", ") + c.name;
    known = known || c.name == camera;
  }
  if (!known) return MakeError(ErrorCode::kNotFound, "no camera '" + camera + "' (cameras: " + names + ")");
  const uint32_t sequence = ++capture_sequence_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    capture_pending_ = true;
  }
  if (Status s = SendOrLose(sensor_, sensor_link::Encode(sensor_link::CaptureRequest{sequence, camera})); !s.ok()) {
    std::lock_guard<std::mutex> lock(mutex_);
    capture_pending_ = false;
    return s.error();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, std::chrono::duration<double>(options_.capture_timeout_s), [&] { return lost_ || captures_.count(sequence); });
  capture_pending_ = false;
  last_feedback_ = WallClock::now();  // the simulated controller was frozen while it rendered
  if (lost_) return Lost();
  auto it = captures_.find(sequence);
  if (it == captures_.end())
    return MakeError(ErrorCode::kTimeout, sensor_.name() + ": no frame from '" + camera + "' within " + std::to_string(options_.capture_timeout_s) + " s");
  sensor_link::CaptureReply reply = std::move(it->second);
  captures_.erase(it);
  if (!reply.ok) return MakeError(ErrorCode::kUnavailable, sensor_.name() + ": " + reply.error);
  return std::move(reply.frame);
}

}  // namespace restock
