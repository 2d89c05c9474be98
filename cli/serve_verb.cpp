// `restock serve`: the simulated cell behind the links a real one provides (sim/cell/robot_server.h),
// paced to wall time, until SIGINT or SIGTERM (or --duration-s wall seconds). `restock run --backend
// remote://HOST:PORT` then runs the same task over the links.
#include <chrono>
#include <csignal>
#include <iostream>
#include <optional>

#include "cli/verbs.h"
#include "sim/scenario/repository_root.h"
#include "sim/sensors/gl_context.h"
#include "sim/cell/robot_server.h"
#include "sim/task/scene_draw.h"

namespace restock {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct ServeVerbOptions {
  std::string scenario;
  std::optional<uint64_t> seed;
  ServeOptions serve;
  bool big_endian = false;
  double duration_s = 0;  // 0: until a signal
};

void Serve(const ServeVerbOptions& opt) {
  const std::string file = opt.scenario.empty() ? RepositoryRoot() + "/scenes/default.yaml" : opt.scenario;
  auto world = BuildServedWorld(LoadReachableScenario(file, opt.seed, DefaultWorldPaths()));
  const uint64_t seed = world->scenario().seed;
  GlContext gl;
  MujocoBackend backend(std::move(world), &gl);
  ServeOptions serve = opt.serve;
  if (opt.big_endian) serve.order = simple_message::ByteOrder::kBigEndian;
  auto server = RobotServer::Bind(backend, serve);
  if (!server.ok()) throw RestockError(server.error());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const int port = server.value().motion_port();
  std::cout << "restock serve: scenario " << file << ", seed " << seed << ", motion " << serve.host << ":" << port
            << ", state " << port + 1 << ", sensors " << port + 2 << std::endl;
  const auto start = std::chrono::steady_clock::now();
  auto within_duration = [&] {
    return opt.duration_s == 0 || std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < opt.duration_s;
  };
  Status s = server.value().Run([&] { return !g_stop && within_duration(); },
                                [](const std::string& line) { std::cerr << "serve " << line << std::endl; });
  const ServeStats& st = server.value().stats();
  std::cout << "restock serve: " << st.cycles << " cycles, " << st.points_executed << " points executed, "
            << st.points_refused << " refused, " << st.watchdog_stops << " watchdog stops, " << st.overruns
            << " late cycles (worst " << 1000 * st.worst_overrun_s << " ms), " << st.connections << " connections" << std::endl;
  if (!s.ok()) throw RestockError(s.error());
}

}  // namespace

void AddServeVerb(CLI::App& app) {
  auto opt = std::make_shared<ServeVerbOptions>();
  CLI::App* verb = app.add_subcommand("serve", "Serve the simulated cell over a robot controller's links (ROS-Industrial "
                                               "Simple Message, as MotoROS) and the restock sensor link");
  verb->add_option("--scenario", opt->scenario, "Scenario YAML file (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--seed", opt->seed, "Override the scenario's seed");
  verb->add_option("--host", opt->serve.host, "IPv4 address to listen on (default 127.0.0.1)");
  verb->add_option("--port", opt->serve.motion_port, "Motion port; state is PORT+1, sensors PORT+2 (default 50240)")
      ->check(CLI::Range(1, 65533));
  verb->add_option("--setpoint-timeout-s", opt->serve.setpoint_timeout_s,
                   "Stop the arm when set points stop for this long (default 0.1)")
      ->check(CLI::PositiveNumber);
  verb->add_flag("--big-endian", opt->big_endian, "Speak Simple Message big-endian (default: little-endian, as MotoROS)");
  verb->add_option("--duration-s", opt->duration_s, "Stop after this many wall seconds (default 0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  verb->callback([opt] { Serve(*opt); });
}

}  // namespace restock
