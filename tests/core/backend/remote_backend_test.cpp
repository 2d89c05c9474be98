#include "core/backend/remote_backend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "core/backend/link_proxy.h"
#include "tests/core/backend/fake_cell.h"

namespace restock {
namespace {

// A stop commanded within 100 ms of the last feedback (the MotoROS watchdog, docs/backend.md).
constexpr double kStopWithin_s = 0.1;

RemoteOptions At(int port) {
  RemoteOptions o;
  o.motion_port = port;
  o.connect_timeout_s = 2;
  return o;
}

bool WaitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return done();
}

TEST(RemoteBackendTest, UrlsNameTheirFaults) {
  const auto ok = ParseRemoteUrl("remote://10.0.0.7:50240");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.value().host, "10.0.0.7");
  EXPECT_EQ(ok.value().motion_port, 50240);
  EXPECT_EQ(ok.value().sensor_host, "");
  EXPECT_EQ(ok.value().sensor_port, 0);
  const auto split = ParseRemoteUrl("remote://10.0.0.7:50240?sensors=cellpc:60000");
  ASSERT_TRUE(split.ok()) << split.error().message;
  EXPECT_EQ(split.value().host, "10.0.0.7");
  EXPECT_EQ(split.value().sensor_host, "cellpc");
  EXPECT_EQ(split.value().sensor_port, 60000);
  for (const auto& [url, part] : std::vector<std::pair<std::string, std::string>>{
           {"sim2", "is not 'sim' or 'remote://HOST:PORT"},
           {"remote://", "has no HOST:PORT"},
           {"remote://robot", "has no HOST:PORT"},
           {"remote://?sensors=pc:1", "has no HOST:PORT after"},
           {"remote://robot:50240?sensor=pc:1", "the only query is '?sensors=HOST:PORT'"},
           {"remote://robot:50240?sensors=pc", "has no HOST:PORT in 'pc'"},
           {"remote://robot:50240?sensors=pc:70000", "port '70000' is not in 1..65535"},
           {"remote://robot:0", "port '0' is not in 1..65533"},
           {"remote://robot:65534", "port '65534'"},
           {"remote://robot:5x", "port '5x'"}}) {
    const auto bad = ParseRemoteUrl(url);
    ASSERT_FALSE(bad.ok()) << url;
    EXPECT_NE(bad.error().message.find(part), std::string::npos) << bad.error().message;
  }
}

TEST(RemoteBackendTest, AnAbsentCellIsNamed) {
  testing::FakeCell cell;  // holds its ports; a client of port - 3 finds nothing listening
  auto b = RemoteBackend::Connect(At(cell.port() - 3));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("motion link: cannot connect to 127.0.0.1:" + std::to_string(cell.port() - 3)),
            std::string::npos)
      << b.error().message;
}

// The sensor bridge on its own host and port: the client connects there, and names it when absent.
TEST(RemoteBackendTest, TheSensorLinkGoesWhereItIsTold) {
  testing::FakeCell cell;
  RemoteOptions o = At(cell.port());
  o.sensor_host = "localhost";
  o.sensor_port = cell.port() + 2;
  auto b = RemoteBackend::Connect(o);
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(b.value()->Info().joints.size(), 2u);
  b.value().reset();
  o.sensor_host = "127.0.0.1";
  o.sensor_port = cell.port() - 1;
  auto absent = RemoteBackend::Connect(o);
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(absent.error().message.find("sensor link: cannot connect to 127.0.0.1:" + std::to_string(cell.port() - 1)),
            std::string::npos)
      << absent.error().message;
}

TEST(RemoteBackendTest, ACellOfAnotherMajorVersionIsRefused) {
  testing::FakeCell cell(testing::TwoJointCell(), /*major=*/2);
  auto b = RemoteBackend::Connect(At(cell.port()));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("the cell speaks version 2.0, this client version 1.0"), std::string::npos) << b.error().message;
}

// 10^5 random commands, most of them bad in one way or another: every point that reaches the
// controller is within the joint limits and one cycle's speed of the point before it, and every
// command the client accepted reached it.
TEST(RemoteBackendTest, NoCommandOutsideTheLimitsEverLeavesTheClient) {
  constexpr int kCommands = 100000;
  testing::FakeCell cell;
  // What leaves the client is checked here, not the link's timeout (the tests below): a second's
  // patience, so that the fake cell's feedback thread, slowed under ThreadSanitizer on 2 cores
  // (60.2 ms late once in CI's cold run), is not a lost link.
  RemoteOptions options = At(cell.port());
  options.link_timeout_s = 1.0;
  auto connected = RemoteBackend::Connect(options);
  ASSERT_TRUE(connected.ok()) << connected.error().message;
  RemoteBackend& b = *connected.value();
  const BackendInfo& info = b.Info();
  const double period = info.command_period_s;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> held(info.joints.size(), 0.0);
  int accepted = 0;
  for (int k = 0; k < kCommands; ++k) {
    std::vector<double> q = held;
    const double kind = unit(rng);
    for (size_t i = 0; i < q.size(); ++i) {
      const JointInfo& j = info.joints[i];
      const double step = j.max_velocity_rad_s * period;
      if (kind < 0.4) q[i] = std::clamp(held[i] + (2 * unit(rng) - 1) * 0.999 * step, j.lower_rad, j.upper_rad);
      else if (kind < 0.55) q[i] = held[i] + (unit(rng) < 0.5 ? -1 : 1) * step * (1.002 + 2 * unit(rng));
      else if (kind < 0.7) q[i] = unit(rng) < 0.5 ? j.upper_rad + 0.5 * unit(rng) : j.lower_rad - 0.5 * unit(rng);
      else if (kind < 0.8) q[i] = unit(rng) < 0.5 ? j.upper_rad : j.lower_rad;  // on the limit: rounding must not cross it
      else if (kind < 0.85) q[i] = unit(rng) < 0.5 ? std::numeric_limits<double>::quiet_NaN() : INFINITY;
      else q[i] = j.lower_rad + (j.upper_rad - j.lower_rad) * unit(rng);
    }
    if (kind >= 0.95) q.push_back(0);  // a wrong size
    Status s = b.SendJointCommand({q});
    while (!s.ok() && s.error().code == ErrorCode::kTimeout) {  // the cell is behind with its replies
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      s = b.SendJointCommand({q});
    }
    if (s.ok()) {
      ++accepted;
      for (size_t i = 0; i < held.size(); ++i) held[i] = static_cast<float>(q[i]);
    } else {
      ASSERT_EQ(s.error().code, ErrorCode::kInvalidArgument) << s.error().message;
    }
  }
  const int sent = accepted + b.stats().trajectories;  // each trajectory adds its point 0
  ASSERT_TRUE(WaitFor([&] { return static_cast<int>(cell.points().size()) == sent; }, 20)) << cell.points().size() << " of " << sent;
  const std::vector<simple_message::JointTrajPtFull> points = cell.points();
  std::vector<double> previous(info.joints.size(), 0.0);
  for (const auto& p : points) {
    JointCommand c;
    for (size_t i = 0; i < info.joints.size(); ++i) c.position_rad.push_back(p.positions[i]);
    const Status valid = ValidateJointCommand(info, c, &previous);
    ASSERT_TRUE(valid.ok()) << "point " << p.sequence << ": " << valid.error().message;
    previous = c.position_rad;
  }
  std::cout << "[measured] " << kCommands << " random commands: " << accepted << " accepted and sent, "
            << kCommands - accepted << " refused before sending, " << b.stats().trajectories << " trajectories\n";
  EXPECT_GT(accepted, kCommands / 4);
  EXPECT_LT(accepted, kCommands * 3 / 4);
}

// The cell falls silent: the client declares the link lost and its STOP_MOTION reaches the cell
// within 100 ms of the last tick.
TEST(RemoteBackendTest, ASilentCellGetsAStopWithin100Ms) {
  testing::FakeCell cell;
  auto b = RemoteBackend::Connect(At(cell.port()));
  ASSERT_TRUE(b.ok()) << b.error().message;
  ASSERT_TRUE(b.value()->WaitForNextCycle().ok());
  cell.set_publishing(false);
  ASSERT_TRUE(WaitFor([&] { return cell.stop_after_last_tick_s().has_value(); }, 2));
  std::cout << "[measured] STOP_MOTION reached the cell " << 1000 * *cell.stop_after_last_tick_s()
            << " ms after its last tick (link timeout " << 1000 * At(0).link_timeout_s << " ms)\n";
  EXPECT_LT(*cell.stop_after_last_tick_s(), kStopWithin_s);
  EXPECT_TRUE(b.value()->link_lost());
  const auto w = b.value()->WaitForNextCycle();
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::kLinkLost);
  EXPECT_NE(w.error().message.find("no joint feedback for"), std::string::npos) << w.error().message;
}

// Through the faulty proxy: a cut link is lost for good until the caller reconnects, explicitly
// and in the log; latency shows in the trajectory's start (a round trip).
TEST(RemoteBackendTest, ReconnectingAfterADropIsTheCallersLoggedDecision) {
  testing::FakeCell cell;
  LinkFaults faults;
  faults.latency_s = 0.01;
  auto proxy = LinkProxy::Start("127.0.0.1", cell.port(), faults);
  ASSERT_TRUE(proxy.ok()) << proxy.error().message;
  auto connected = RemoteBackend::Connect(At(proxy.value()->port()));
  ASSERT_TRUE(connected.ok()) << connected.error().message;
  RemoteBackend& b = *connected.value();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(b.SendJointCommand({{0.01, 0.0}}).ok());
  const double start_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(start_s, 2 * faults.latency_s);  // START_TRAJ_MODE there and back; point 0 goes with point 1
  proxy.value()->Disconnect();
  ASSERT_TRUE(WaitFor([&] { return b.link_lost(); }, 1));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(b.link_lost());  // the proxy would take a new connection: none is made unasked
  ASSERT_TRUE(b.Reconnect("test: the operator checked the cell").ok());
  EXPECT_FALSE(b.link_lost());
  EXPECT_TRUE(b.WaitForNextCycle().ok());
  bool logged = false;
  for (const LinkEvent& e : b.events()) logged = logged || e.what == "reconnecting, by the caller's decision: test: the operator checked the cell";
  EXPECT_TRUE(logged);
  EXPECT_GT(proxy.value()->forwarded(), 0);
}

// Retransmissions hold a link's stream back, in order: ticks arrive late but never reordered, and
// a stall beyond the link timeout is a lost link.
TEST(RemoteBackendTest, LossOnTheLinkDelaysInOrder) {
  testing::FakeCell cell;
  LinkFaults faults;
  faults.loss = 0.05;
  faults.retransmit_s = 0.025;  // well below the link timeout: late, not lost
  auto proxy = LinkProxy::Start("127.0.0.1", cell.port(), faults);
  ASSERT_TRUE(proxy.ok());
  auto b = RemoteBackend::Connect(At(proxy.value()->port()));
  ASSERT_TRUE(b.ok()) << b.error().message;
  double last = b.value()->Now();
  for (int k = 0; k < 100; ++k) {
    auto t = b.value()->WaitForNextCycle();
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_GT(t.value(), last);
    last = t.value();
  }
  EXPECT_GT(proxy.value()->retransmitted(), 0);
  EXPECT_FALSE(b.value()->link_lost());
}

// The delay the executor allows follows the link: directly, the fake cell answers within the
// cycle; through a proxy adding 30 ms each way, every point's round trip is over 60 ms, so the
// delay is at least one cycle more than that.
TEST(RemoteBackendTest, TheCommandDelayFollowsThePointRoundTrips) {
  auto delay_after_a_second = [](RemoteBackend& b) {
    for (int k = 0; k < 50; ++k) {
      EXPECT_TRUE(b.SendJointCommand({{0.0, 0.0}}).ok());
      EXPECT_TRUE(b.WaitForNextCycle().ok());
    }
    return b.CommandDelayS();
  };
  testing::FakeCell cell;
  auto direct = RemoteBackend::Connect(At(cell.port()));
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  EXPECT_EQ(direct.value()->CommandDelayS(), 0.02);  // before any point: one cycle
  const double near = delay_after_a_second(*direct.value());
  direct.value().reset();
  LinkFaults faults;
  faults.latency_s = 0.03;
  auto proxy = LinkProxy::Start("127.0.0.1", cell.port(), faults);
  ASSERT_TRUE(proxy.ok());
  auto far = RemoteBackend::Connect(At(proxy.value()->port()));
  ASSERT_TRUE(far.ok()) << far.error().message;
  const double slow = delay_after_a_second(*far.value());
  std::cout << "[measured] command delay " << near * 1000 << " ms directly, " << slow * 1000
            << " ms at 30 ms each way (longest point round trip " << far.value()->stats().max_point_round_trip_s * 1000
            << " ms)\n";
  EXPECT_GE(near, 0.04 - 1e-9);  // a cycle to play, and at least one more rounded up
  EXPECT_GE(far.value()->stats().max_point_round_trip_s, 0.06);
  EXPECT_GE(slow, 0.02 + 0.06);
  EXPECT_GT(slow, near);
}

}  // namespace
}  // namespace restock
