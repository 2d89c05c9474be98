// Prints the world's speed: physics steps per second and real-time factor with the arm moving,
// and depth frames per second through OSMesa at 640x480 and 1280x720.
//   bench_world [--sim-seconds S] [--frames N] [--profile] [--timestep 0.0005|0.001|0.002]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench/common/bench_output.h"
#include "bench/common/markdown_table.h"
#include "sim/scenario/repository_root.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/sensors/depth_noise.h"
#include "sim/world/step_profile.h"

using namespace restock;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::unique_ptr<World> DefaultWorld(int width, int height, double timestep_s = 0.001, bool sleep_products = true) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario s = LoadScenario(RepositoryRoot() + "/scenes/default.yaml", paths.assets_dir);
  s.cameras[0].width = width;
  s.cameras[0].height = height;
  s.sleep_products = sleep_products;
  s.timestep_s = timestep_s;
  return World::Build(std::move(s), paths);
}

struct PhysicsRun {
  double wall_s = 0, sleeping = 0;  // mean sleeping products, sampled every 20 ms
  std::optional<StepProfile> profile;
};

// The arm sweeps S, L, E, U with 0.5 Hz cosines streamed at 50 Hz for `sim_seconds`.
std::optional<PhysicsRun> Sweep(bool sleep_products, double timestep_s, double sim_seconds, bool profile) {
  MujocoBackend backend(DefaultWorld(1280, 720, timestep_s, sleep_products), nullptr);
  const std::vector<double> q0 = backend.ReadJointState().value().position_rad;
  const int cycles = static_cast<int>(sim_seconds / backend.Info().command_period_s);
  std::optional<StepProfiler> profiler;
  if (profile) profiler.emplace(backend.mutable_world());
  PhysicsRun run;
  const auto t0 = Clock::now();
  for (int k = 1; k <= cycles; ++k) {
    const double t = k * backend.Info().command_period_s;
    std::vector<double> q = q0;
    for (int j : {0, 1, 2, 3}) q[j] += 0.4 * (1 - std::cos(M_PI * t));
    if (!backend.SendJointCommand({q}).ok() || !backend.WaitForNextCycle().ok()) {
      std::fprintf(stderr, "bench_world: the backend refused the stream at t = %.2f s\n", t);
      return std::nullopt;
    }
    if (profiler) profiler->Sample();
    run.sleeping += backend.SleepingProducts() / static_cast<double>(cycles);
  }
  run.wall_s = Seconds(t0, Clock::now());
  if (profiler) run.profile = profiler->Read();
  return run;
}

// MuJoCo's own stage timers; what the step does not cover is ours (set points, pad friction, sleep).
void PrintProfile(const StepProfile& p, double wall_s, double steps, const char* label) {
  const double per_step_us = 1e6 * wall_s / steps;
  std::printf("profile, %s (--profile: MuJoCo's timers on, which cost a little): %d steps, %.1f contacts, %.1f "
              "constraint rows, %.1f solver iterations per step (sampled each 20 ms)\n\n",
              label, p.steps, p.contacts, p.constraint_rows, p.solver_iterations);
  MarkdownTable table{{"stage", "us per step", "share of the wall time"}, {}};
  for (const StepStage& s : p.stages)
    table.rows.push_back({s.name, Fixed(s.us_per_step, 1), Percent(s.us_per_step / per_step_us, 0)});
  table.rows.push_back({"outside mj_step (ours)", Fixed(per_step_us - p.stages[0].us_per_step, 1),
                        Percent(1 - p.stages[0].us_per_step / per_step_us, 0)});
  PrintTable(std::cout, table);
  std::cout << "\n" << std::flush;
}

// The renderer alone, and the whole capture (render + camera noise model), at two sizes.
bool PrintDepthTable(int frames) {
  GlContext gl;
  MarkdownTable table{{"depth frame", "render only", "render + noise", "frames/s (capture)",
                       "stereo model alone, 1 thread"},
                      {}};
  for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
    MujocoBackend cam(DefaultWorld(w, h), &gl);
    cam.CaptureDepth("tray");  // warm-up: shader compilation, buffer allocation
    const auto r0 = Clock::now();
    for (int f = 0; f < frames; ++f) cam.renderer()->RenderDepth(0);
    const double render = Seconds(r0, Clock::now()) / frames;
    const auto c0 = Clock::now();
    for (int f = 0; f < frames; ++f)
      if (!cam.CaptureDepth("tray").ok()) return false;
    const double capture = Seconds(c0, Clock::now()) / frames;
    // The camera model on one core, on the frame the renderer gave (its surfaces matte).
    const DepthImage clean = cam.renderer()->RenderDepth(0);
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    DepthCameraModel model;
    DepthImage noisy = clean;
    model.Apply(noisy, DepthNoiseConfig{}, 1);  // warm-up: the model's buffers
    const auto m0 = Clock::now();
    for (int f = 0; f < frames; ++f) {
      noisy.depth_m = clean.depth_m;
      model.Apply(noisy, DepthNoiseConfig{}, static_cast<uint64_t>(f));
    }
    const double model_s = Seconds(m0, Clock::now()) / frames;
    omp_set_num_threads(threads);
    table.rows.push_back({std::to_string(w) + "x" + std::to_string(h), Fixed(render * 1000, 1) + " ms",
                          Fixed(capture * 1000, 1) + " ms", Fixed(1.0 / capture, 1),
                          Fixed(model_s * 1000, 1) + " ms"});
  }
  PrintTable(std::cout, table);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double sim_seconds = 10.0;
  int frames = 30;
  bool profile = false;
  double timestep_s = 0.001;  // the scenario's default
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--profile")) profile = true;
    if (!std::strcmp(argv[i], "--sim-seconds") && i + 1 < argc) sim_seconds = std::atof(argv[++i]);
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--timestep") && i + 1 < argc) timestep_s = std::atof(argv[++i]);
  }
  if (timestep_s != 0.0005 && timestep_s != 0.001 && timestep_s != 0.002) {
    std::fprintf(stderr, "bench_world: --timestep must be 0.0005, 0.001 or 0.002 (the scenario's choices)\n");
    return 2;
  }
  std::string command = "bench_world";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  const char* lp = std::getenv("LP_NUM_THREADS");
  PrintBenchHeader(std::cout, command, std::string("default scenario, LP_NUM_THREADS=") +
                                           (lp ? lp : "(unset: llvmpipe uses all cores)"));
  std::cout << "\n";

  // Physics: the same sweep with products sleeping at rest (the default) and all awake.
  const double steps = sim_seconds / timestep_s;
  MarkdownTable physics{{"physics, arm sweeping", "timestep", "simulated", "products asleep (mean)", "wall", "steps/s",
                         "real-time factor"},
                        {}};
  std::vector<std::pair<PhysicsRun, const char*>> runs;
  for (bool sleep : {true, false}) {
    const auto run = Sweep(sleep, timestep_s, sim_seconds, profile);
    if (!run) return 1;
    const char* label = sleep ? "products sleep at rest (default)" : "every product awake";
    physics.rows.push_back({label, Fixed(timestep_s * 1000, 0) + " ms", Fixed(sim_seconds, 1) + " s",
                            Fixed(run->sleeping, 1), Fixed(run->wall_s, 2) + " s", Fixed(steps / run->wall_s, 0),
                            Fixed(sim_seconds / run->wall_s, 1)});
    runs.push_back({*run, sleep ? "products sleeping at rest" : "every product awake"});
  }
  PrintTable(std::cout, physics);
  std::cout << "\n";
  if (profile)
    for (auto it = runs.rbegin(); it != runs.rend(); ++it) PrintProfile(*it->first.profile, it->first.wall_s, steps, it->second);
  if (!PrintDepthTable(frames)) return 1;
  std::cout << "\ntargets: real-time factor >= 10 at 1 kHz physics (>= 20 for the physics alone); a "
               "1280x720 depth frame in <= 50 ms\n";
  return 0;
}
