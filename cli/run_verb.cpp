// `restock run`: the whole shelf-refill task on a scenario (sim/task/task_run.h): every target taken
// from the tray and placed on the shelf in closed loop, judged from ground truth; result.json and
// pictures in --out.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "batch/result_json.h"
#include "batch/build_info.h"
#include "bench/common/bench_output.h"
#include "cli/common_options.h"
#include "sim/task/task_records.h"
#include "cli/verbs.h"
#include "core/viz/execution_plots.h"
#include "core/viz/video_writer.h"
#include "sim/scenario/repository_root.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/task/task_run.h"

namespace restock {
namespace {

struct RunVerbOptions {
  TaskRunOptions task;
  std::string targets;  // comma-separated
  bool no_reactive = false;
  int threads = 0;  // 0: OpenMP's default (every hardware thread)
  int video_fps = 5;   // frames of the workspace camera per simulated second (0: no video)
  std::string out;
};

void RunTask(RunVerbOptions opt) {
  opt.task.targets = TargetList(opt.targets);
  opt.task.reactive = !opt.no_reactive;
  const std::filesystem::path out(opt.out);
  std::filesystem::create_directories(out);
  GlContext gl;
  TaskWatch watch;
  Renderer* renderer = nullptr;  // the run's, once it has begun
  int workspace = -1;
  std::unique_ptr<VideoWriter> video;
  watch.scene = [&](World& world, Renderer* scene_renderer, const std::string& moment) {
    renderer = scene_renderer;
    if (!renderer) return;
    const auto& cams = world.scenario().cameras;
    for (size_t c = 0; c < cams.size(); ++c)
      if (cams[c].name == "workspace") workspace = static_cast<int>(c);
    if (workspace < 0) return;
    ThrowIfError(WritePng(renderer->RenderColour(workspace), (out / ("workspace_" + moment + ".png")).string()));
    if (moment == "before" && opt.video_fps > 0) {
      const CameraConfig& cam = cams[workspace];
      auto v = VideoWriter::Open((out / "run.mp4").string(), cam.width, cam.height, opt.video_fps);
      if (!v.ok()) throw RestockError(v.error());
      video = std::move(v).value();
    }
  };
  // Every executed cycle whose time crosses a frame's: the video plays at the simulation's pace.
  double next_frame_s = 0, video_wall_s = 0;
  watch.cycle = [&](const World& world, const TargetRecord&, const ExecutionSample&) {
    if (!video || world.sim_time_s() < next_frame_s) return;
    const auto t0 = std::chrono::steady_clock::now();
    next_frame_s = world.sim_time_s() + 1.0 / opt.video_fps - 1e-9;
    ThrowIfError(video->Add(renderer->RenderColour(workspace)));
    video_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const TaskRunResult result = RunShelfRefill(opt.task, gl, watch);
  if (video) ThrowIfError(video->Close());

  nlohmann::json j;
  std::ostringstream command;
  command << "restock run --scenario " << opt.task.scenario << " --seed " << result.seed << " --planner "
          << opt.task.planner << PlanningBudgetArguments(opt.task.planning_budget) << " --grasp-control " << opt.task.grasp_control << (opt.no_reactive ? " --no-reactive" : "")
          << (opt.targets.empty() ? "" : " --targets " + opt.targets)
          << (opt.threads > 0 ? " --threads " + std::to_string(opt.threads) : "")
          << (opt.task.backend != "sim" ? " --backend " + opt.task.backend : "") << " --out " << opt.out;
  j["command"] = command.str();
  j["machine"] = MachineLine();
  j["threads"] = omp_get_max_threads();
  j["scenario"] = result.scenario_file;
  j["seed"] = result.seed;
  j["robot"] = std::filesystem::relative(result.robot_description, RepositoryRoot()).string();
  j["options"] = {{"planner", opt.task.planner}, {"reactive", opt.task.reactive},
                  {"grasp_control", opt.task.grasp_control}, {"method", opt.task.method}, {"board", opt.task.board},
                  {"planning_budget", BudgetJson(opt.task.planning_budget)}, {"settle_s", opt.task.settle_s}, {"turn_budget_s", opt.task.turn_budget_s}};
  j["version"] = RestockVersion();
  j["randomization"] = RandomizationJson(result.randomization);
  j["faults"] = FaultsJson(result);
  j["calibration_error"] = {{"trans_mm", result.calibration_error_mm}, {"rot_deg", result.calibration_error_deg}};
  int successes = 0;
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetRecord& r : result.targets) {
    targets.push_back(TargetRecordJson(r));
    successes += r.success();
  }
  j["targets"] = targets;
  j["stopped_early"] = result.stopped_early;
  if (result.backend != "sim")
    j["link"] = {{"backend", result.backend}, {"skipped_ticks", result.skipped_ticks}, {"events", result.link_events}};
  // The execute stages' wall times include rendering the video's frames; this is how much.
  j["video"] = {{"file", video ? "run.mp4" : ""}, {"fps", opt.video_fps}, {"frames", video ? video->frames() : 0},
                {"render_wall_s", video_wall_s}};
  j["totals"] = {{"targets", result.targets.size()}, {"successes", successes}};
  WriteResultJson(out / "result.json", j);

  for (const TargetRecord& r : result.targets) {
    if (r.execution.log.empty()) continue;
    ThrowIfError(WritePng(GraspForcePlot(r.execution, "grasp force, " + r.label + " (Figures 20-21)", 2, 4),
                   (out / ("grasp_forces_" + r.label + ".png")).string()));
    ThrowIfError(WritePng(ProximityPlot(r.execution, ReactiveMotionConfig{}, 0), (out / ("proximity_" + r.label + ".png")).string()));
    ThrowIfError(WritePng(TrackingPlot(r.execution, 0, result.joint_names), (out / ("joints_" + r.label + ".png")).string()));
  }
  std::cout << "# " << j["command"].get<std::string>() << "\n# " << MachineLine() << "\n";
  for (const TargetRecord& r : result.targets) {
    std::cout << std::left << std::setw(4) << r.label << std::right << (r.success() ? "success" : "failure");
    if (!r.success()) std::cout << " (" << ToString(r.cause) << ": " << r.message.substr(0, 160) << ")";
    std::cout << std::fixed << std::setprecision(1);
    if (!r.execution.log.empty()) std::cout << ", place error " << 1000 * r.verdict.position_error_m << " mm";
    std::cout << ", " << TurnWallSeconds(r) << " s\n";
  }
  if (!result.stopped_early.empty()) std::cout << "stopped early " << result.stopped_early << "\n";
  std::cout << successes << " of " << result.targets.size() << " placed; wrote " << out.string() << "/result.json\n";
}

}  // namespace

void AddRunVerb(CLI::App& app) {
  auto opt = std::make_shared<RunVerbOptions>();
  opt->task.scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand("run", "Run the whole shelf-refill task: perceive, map, plan and execute each "
                                         "target in closed loop, judged from ground truth");
  verb->add_option("--scenario", opt->task.scenario, "Scenario YAML file (default: scenes/default.yaml)")
      ->check(CLI::ExistingFile);
  verb->add_option("--seed", opt->task.seed, "Override the scenario's seed");
  verb->add_option("--targets", opt->targets, "Tray labels in order, comma-separated (default: every tray product "
                                              "the gripper spans)");
  verb->add_option("--planner", opt->task.planner, "STOMP (default) or an OMPL planner");
  verb->add_flag("--no-reactive", opt->no_reactive, "Switch the proximity layer off");
  verb->add_option("--grasp-control", opt->task.grasp_control, "slipping (default) | static | constant")
      ->check(CLI::IsMember({"slipping", "static", "constant"}));
  verb->add_option("--method", opt->task.method, "OPRANSAC implementation: fast (default) | paper")
      ->check(CLI::IsMember({"fast", "paper"}));
  verb->add_option("--board", opt->task.board, "Shelf board to place on (default 1)");
  AddPlanningBudgetOptions(verb, &opt->task.planning_budget);
  AddThreadsOption(verb, &opt->threads);
  verb->add_option("--video-fps", opt->video_fps, "Frames per simulated second of run.mp4, the workspace camera's "
                                                  "view of every executed motion (default 5; 0: no video)")
      ->check(CLI::Range(0, 50));
  verb->add_option("--backend", opt->task.backend,
                   "sim (default: the simulator in this process) or remote://HOST:PORT (restock serve, or a cell; docs/backend.md)");
  verb->add_option("--out", opt->out, "Folder for result.json and the pictures")->required();
  verb->callback([opt] { RunTask(*opt); });
}

}  // namespace restock
