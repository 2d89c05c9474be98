// A minimal cell for the remote backend's tests, with no simulator: it answers HELLO with a given
// description, publishes a tick every period (joint feedback at the last point it took, an idle
// gripper and proximity), takes every trajectory point and records it, and notes when STOP_MOTION
// arrives. Its ticks can be switched off to play a cell that falls silent.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <poll.h>
#include <unistd.h>

#include "core/backend/robot_backend.h"
#include "core/backend/sensor_link.h"
#include "core/backend/simple_message.h"
#include "core/backend/tcp_link.h"

namespace restock::testing {

namespace sm = simple_message;

/// S and L of an arm, at rest at 0, with the SIA5F's limits.
inline BackendInfo TwoJointCell() {
  BackendInfo info;
  info.joints = {{"S", -3.13, 3.13, 3.49}, {"L", -1.91, 1.91, 3.49}};
  info.command_period_s = 0.02;
  info.gripper_max_opening_m = 0.055;
  info.gripper_max_force_n = 30;
  CameraInfo cam;
  cam.name = "tray";
  cam.intrinsics = {4, 3, 3, 3, 2, 1.5};
  info.cameras = {cam};
  return info;
}

class FakeCell {
 public:
  using Clock = std::chrono::steady_clock;

  explicit FakeCell(BackendInfo info = TwoJointCell(), uint16_t major = sensor_link::kVersionMajor)
      : info_(std::move(info)), major_(major), held_(info_.joints.size(), 0.0) {
    for (int base = 41000 + static_cast<int>(::getpid() % 4000) * 3; base < 65000 && port_ == 0; base += 3) {
      bool all = true;
      for (int k = 0; k < 3 && all; ++k) {
        auto l = TcpListener::Listen("127.0.0.1", base + k);
        if (l.ok()) listeners_[k] = std::move(l).value();
        else all = false;
      }
      if (all) port_ = base;
    }
    thread_ = std::thread([this] { Loop(); });
  }
  ~FakeCell() {
    stop_ = true;
    thread_.join();
  }
  int port() const { return port_; }
  void set_publishing(bool on) { publishing_ = on; }
  std::vector<sm::JointTrajPtFull> points() {
    std::lock_guard<std::mutex> lock(mutex_);
    return points_;
  }
  /// Seconds from the last tick sent to STOP_MOTION's arrival, once it came.
  std::optional<double> stop_after_last_tick_s() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stop_at_) return std::nullopt;
    return std::chrono::duration<double>(*stop_at_ - last_tick_).count();
  }

 private:
  void Tick() {
    sm::JointFeedback f;
    f.valid_fields = sm::kValidTime | sm::kValidPosition;
    f.time = static_cast<float>(time_s_);
    for (size_t i = 0; i < held_.size(); ++i) f.positions[i] = static_cast<float>(held_[i]);
    if (clients_[1].open()) (void)clients_[1].Send(sm::Encode(f, sm::ByteOrder::kLittleEndian));
    GripperReading g;
    g.stamp_s = time_s_;
    g.opening_m = info_.gripper_max_opening_m;
    ProximityReading p;
    p.stamp_s = time_s_;
    if (clients_[2].open()) {
      (void)clients_[2].Send(sensor_link::Encode(g));
      (void)clients_[2].Send(sensor_link::Encode(p));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    last_tick_ = Clock::now();
  }

  void Handle(int link, const sm::Message& m) {
    const auto order = sm::ByteOrder::kLittleEndian;
    if (link == 2 && m.type == sensor_link::kHello) {
      sensor_link::HelloReply r;
      r.major = major_;
      r.info = info_;
      (void)clients_[2].Send(sensor_link::Encode(r));
    } else if (link == 0 && m.type == sm::kMotoMotionCtrl) {
      const sm::MotionCtrl c = sm::DecodeMotionCtrl(m, order).value();
      if (c.command == sm::kStopMotion) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!stop_at_) stop_at_ = Clock::now();
      }
      sm::MotionReply r;
      r.sequence = c.sequence;
      r.command = c.command;
      (void)clients_[0].Send(sm::Encode(r, order));
    } else if (link == 0 && m.type == sm::kJointTrajPtFull) {
      const sm::JointTrajPtFull p = sm::DecodeJointTrajPtFull(m, order).value();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        points_.push_back(p);
      }
      for (size_t i = 0; i < held_.size(); ++i) held_[i] = p.positions[i];
      sm::MotionReply r;
      r.sequence = p.sequence;
      r.command = sm::kJointTrajPtFull;
      (void)clients_[0].Send(sm::Encode(r, order));
    }
  }

  void Loop() {
    auto next = Clock::now();
    while (!stop_) {
      for (int k = 0; k < 3; ++k) {
        auto c = listeners_[k].Accept(0);
        if (c.ok() && c.value())
          clients_[k] = MessageChannel(std::move(*c.value()), k == 2 ? sensor_link::kOrder : sm::ByteOrder::kLittleEndian,
                                       k == 2 ? sensor_link::kMaxLength : 4096, "fake cell");
      }
      for (int k = 0; k < 3; ++k) {
        if (!clients_[k].open()) continue;
        auto m = clients_[k].Receive(0);
        while (m.ok() && m.value()) {
          Handle(k, *m.value());
          m = clients_[k].Buffered();
        }
      }
      if (Clock::now() >= next) {
        next += std::chrono::milliseconds(20);
        if (publishing_) {
          Tick();
          time_s_ += info_.command_period_s;
        }
      }
      pollfd none{};
      ::poll(&none, 0, 1);
    }
  }

  BackendInfo info_;
  uint16_t major_;
  std::vector<double> held_;
  TcpListener listeners_[3];
  MessageChannel clients_[3];
  int port_ = 0;
  double time_s_ = 0;
  std::atomic<bool> stop_{false}, publishing_{true};
  std::mutex mutex_;
  std::vector<sm::JointTrajPtFull> points_;
  std::optional<Clock::time_point> stop_at_;
  Clock::time_point last_tick_;
  std::thread thread_;
};

}  // namespace restock::testing
