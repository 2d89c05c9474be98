// A simulated cell served on free loopback ports by a thread that owns its world and GL context:
// what `restock serve` runs, for the tests of the remote backend and of the task over the link.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/backend/remote_backend.h"
#include "sim/gl_context.h"
#include "sim/robot_server.h"

namespace restock::testing {

/// A scenario's world served on free loopback ports by a thread that owns it (and its GL context).
class ServedWorld {
 public:
  explicit ServedWorld(const std::string& scenario, std::optional<uint64_t> seed = std::nullopt, bool with_gl = false) {
    std::promise<int> port;
    auto bound = port.get_future();
    thread_ = std::thread([this, scenario, seed, with_gl, &port] {
      std::unique_ptr<GlContext> gl = with_gl ? std::make_unique<GlContext>() : nullptr;
      MujocoBackend backend(BuildServedWorld(scenario, seed), gl.get());
      ServeOptions options;
      options.motion_port = 0;
      auto server = RobotServer::Bind(backend, options);
      if (!server.ok()) {
        port.set_value(-1);
        return;
      }
      port.set_value(server.value().motion_port());
      status_ = server.value().Run([this] { return !stop_; }, [this](const std::string& line) {
        std::lock_guard<std::mutex> lock(mutex_);
        log_ += line + "\n";
      });
      stats_ = server.value().stats();
    });
    port_ = bound.get();
  }
  ~ServedWorld() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return port_; }
  std::string url() const { return "remote://127.0.0.1:" + std::to_string(port_); }
  std::string log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  const ServeStats& stats() const { return stats_; }  // after Stop()

  std::unique_ptr<RemoteBackend> Connect() {
    RemoteOptions o;
    o.motion_port = port_;
    auto b = RemoteBackend::Connect(o);
    EXPECT_TRUE(b.ok()) << b.error().message;
    return b.ok() ? std::move(b).value() : nullptr;
  }

 private:
  std::thread thread_;
  std::atomic<bool> stop_{false};
  int port_ = -1;
  std::mutex mutex_;
  std::string log_;
  Status status_;
  ServeStats stats_;
};

}  // namespace restock::testing
