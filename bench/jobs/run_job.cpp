#include "bench/jobs/run_job.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "batch/build_info.h"
#include "batch/result_json.h"
#include "bench/common/bench_output.h"
#include "core/common/number_text.h"
#include "core/viz/execution_plots.h"
#include "core/viz/video_writer.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/task_records.h"

namespace restock {
namespace {

// The workspace camera's pictures at the run's moments and its video of every executed motion.
class WorkspaceRecorder {
 public:
  WorkspaceRecorder(std::filesystem::path out, int video_fps) : out_(std::move(out)), video_fps_(video_fps) {}

  TaskWatch Watch() {
    TaskWatch watch;
    watch.scene = [this](World& world, Renderer* renderer, const std::string& moment) { OnScene(world, renderer, moment); };
    watch.cycle = [this](const World& world, const TargetRecord& rec, const ExecutionSample&) {
      OnCycle(world);
      OnFailureMoment(world, rec);
      slip_[rec.label].push_back({rec.slip_mm, rec.slip_deg});
    };
    return watch;
  }

  /// The running maximum of the product's slip in the hand (mm, deg) after each executed cycle of `label`.
  const std::vector<std::pair<double, double>>& Slip(const std::string& label) const {
    static const std::vector<std::pair<double, double>> none;
    auto it = slip_.find(label);
    return it == slip_.end() ? none : it->second;
  }

  void Close() {
    if (video_) ThrowIfError(video_->Close());
  }

  /// Per target, the picture of the moment its turn first went wrong: result.json's failure_moments.
  nlohmann::json MomentsJson() const { return moments_; }

  // What result.json records of the video; its render time is inside the execute stages' wall times.
  nlohmann::json VideoJson() const {
    return {{"file", video_ ? "run.mp4" : ""}, {"fps", video_fps_}, {"frames", video_ ? video_->frames() : 0},
            {"render_wall_s", video_wall_s_}};
  }

 private:
  void OnScene(World& world, Renderer* renderer, const std::string& moment) {
    renderer_ = renderer;
    if (!renderer_) return;
    const auto& cams = world.scenario().cameras;
    for (size_t c = 0; c < cams.size(); ++c)
      if (cams[c].name == "workspace") workspace_ = static_cast<int>(c);
    if (workspace_ < 0) return;
    ThrowIfError(WritePng(renderer_->RenderColour(workspace_), (out_ / ("workspace_" + moment + ".png")).string()));
    if (moment == "before" && video_fps_ > 0) {
      const CameraConfig& cam = cams[workspace_];
      auto v = VideoWriter::Open((out_ / "run.mp4").string(), cam.width, cam.height, video_fps_);
      if (!v.ok()) throw RestockError(v.error());
      video_ = std::move(v).value();
    }
  }

  // Every executed cycle whose time crosses a frame's: the video plays at the simulation's pace.
  void OnCycle(const World& world) {
    if (!video_ || world.sim_time_s() < next_frame_s_) return;
    const auto t0 = std::chrono::steady_clock::now();
    next_frame_s_ = world.sim_time_s() + 1.0 / video_fps_ - 1e-9;
    ThrowIfError(video_->Add(renderer_->RenderColour(workspace_)));
    video_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // The workspace camera's picture of the first cycle at which the judge has something against the
  // turn (a press it counts, the product slipped past its bound in the hand), once per target:
  // what went wrong can be seen where it happened, not only in the picture after the run.
  void OnFailureMoment(const World& world, const TargetRecord& rec) {
    if (!renderer_ || workspace_ < 0 || moments_.contains(rec.label)) return;
    const SlipCriteria slip;
    std::ostringstream what;
    if (rec.peak_press.force_n > kPressThresholdN)
      what << "press " << Fixed(rec.peak_press.force_n, 1) << " N, " << rec.peak_press.pair;
    else if (rec.slip_mm > 1000 * slip.slip_m || rec.slip_deg > slip.slip_deg)
      what << "slipped " << Fixed(rec.slip_mm, 1) << " mm / " << Fixed(rec.slip_deg, 1) << " deg in the grasp";
    else
      return;
    const std::string file = "failure_" + rec.label + ".png";
    ThrowIfError(WritePng(renderer_->RenderColour(workspace_), (out_ / file).string()));
    moments_[rec.label] = {{"file", file}, {"sim_t_s", world.sim_time_s()}, {"what", what.str()}};
    // Where run.mp4 shows it: its latest frame, at most one frame period before this moment (the
    // frames play at video_fps_; the video skips what takes no simulated time).
    if (video_ && video_->frames() > 0)
      moments_[rec.label]["video_t_s"] = static_cast<double>(video_->frames() - 1) / video_fps_;
  }

  std::filesystem::path out_;
  int video_fps_;
  Renderer* renderer_ = nullptr;  // the run's, once it has begun
  int workspace_ = -1;
  std::unique_ptr<VideoWriter> video_;
  double next_frame_s_ = 0, video_wall_s_ = 0;
  std::map<std::string, std::vector<std::pair<double, double>>> slip_;
  nlohmann::json moments_ = nlohmann::json::object();
};

// The command that reruns this job, as typed.
std::string RunCommand(const RunJobOptions& opt, uint64_t seed) {
  std::ostringstream command;
  command << "restock run --scenario " << opt.task.scenario << " --seed " << seed << " --planner "
          << opt.task.planner << PlanningBudgetArguments(opt.task.planning_budget) << " --grasp-control "
          << opt.task.grasp_control << (opt.no_reactive ? " --no-reactive" : "")
          << (opt.targets.empty() ? "" : " --targets " + opt.targets)
          << (opt.threads > 0 ? " --threads " + std::to_string(opt.threads) : "")
          << (opt.task.retries != TaskRunOptions{}.retries ? " --retries " + std::to_string(opt.task.retries) : "")
          << NonDefaultArgument("carry-tilt-deg", opt.task.carry_tilt_deg, kCarriedTiltDeg)
          << (opt.task.backend != "sim" ? " --backend " + opt.task.backend : "") << " --out " << opt.out;
  return command.str();
}

// result.json: the run's setting, draws and faults, then one record per target.
nlohmann::json RunJson(const RunJobOptions& opt, const TaskRunResult& result, const WorkspaceRecorder& recorder) {
  nlohmann::json j = SceneRecordJson(result);  // seed, tray draw, randomisation, faults, targets
  j["command"] = RunCommand(opt, result.seed);
  j["machine"] = MachineLine();
  j["threads"] = omp_get_max_threads();
  j["scenario"] = result.scenario_file;
  j["robot"] = std::filesystem::relative(result.robot_description, RepositoryRoot()).string();
  j["options"] = {{"planner", opt.task.planner}, {"reactive", opt.task.reactive},
                  {"grasp_control", opt.task.grasp_control}, {"method", opt.task.method}, {"board", opt.task.board},
                  {"planning_budget", BudgetJson(opt.task.planning_budget)}, {"settle_s", opt.task.settle_s},
                  {"turn_budget_s", opt.task.turn_budget_s}, {"retries", opt.task.retries},
                  {"carry_tilt_deg", opt.task.carry_tilt_deg}};
  j["version"] = RestockVersion();
  j["calibration_error"] = {{"trans_mm", result.calibration_error_mm}, {"rot_deg", result.calibration_error_deg}};
  const auto successes = std::count_if(result.targets.begin(), result.targets.end(),
                                       [](const TargetRecord& r) { return r.success(); });
  j["stopped_early"] = result.stopped_early;
  if (result.backend != "sim")
    j["link"] = {{"backend", result.backend}, {"skipped_ticks", result.skipped_ticks}, {"events", result.link_events}};
  j["video"] = recorder.VideoJson();
  j["failure_moments"] = recorder.MomentsJson();  // per target: failure_<label>.png, when and what
  j["totals"] = {{"targets", result.targets.size()}, {"successes", successes}};
  return j;
}

// Every executed cycle of a target as a table, to find the moment a grasp went wrong: the phase,
// the gripper and its pads' readings, the slip in the hand so far, and the reactive layer's
// largest joint displacement and which sensors triggered it.
void WriteCyclesCsv(const std::filesystem::path& file, const ExecutionResult& e,
                    const std::vector<std::pair<double, double>>& slip) {
  std::ofstream csv(file);
  csv << "t_s,phase,action,opening_mm,grip_command_n,normal_n_0,normal_n_1,tangential_n_0,tangential_n_1,"
         "torsion_nm_0,torsion_nm_1,slip_velocity_rad_s,slip_max_mm,slip_max_deg,reactive_rad,triggers\n";
  for (size_t k = 0; k < e.log.size(); ++k) {
    const ExecutionSample& s = e.log[k];
    const auto [mm, deg] = k < slip.size() ? slip[k] : std::pair<double, double>{0, 0};
    csv << s.t_s << "," << s.phase << "," << s.action << "," << 1000 * s.opening_m << "," << s.grip_command_n << ","
        << s.normal_n[0] << "," << s.normal_n[1] << "," << s.tangential_n[0] << "," << s.tangential_n[1] << ","
        << s.torsion_nm[0] << "," << s.torsion_nm[1] << "," << s.slip_velocity_rad_s << "," << mm << "," << deg << ","
        << (s.delta_q.size() ? s.delta_q.cwiseAbs().maxCoeff() : 0.0) << "," << s.trigger[0] << s.trigger[1] << s.trigger[2]
        << s.trigger[3] << "\n";
  }
  if (!csv) ThrowInvalid("cannot write '" + file.string() + "'");
}

// Per executed target: grip force (Figures 20-21), proximity and joint tracking over time, and
// every cycle as a table.
void WritePlots(const std::filesystem::path& out, const TaskRunResult& result, const WorkspaceRecorder& recorder) {
  for (const TargetRecord& r : result.targets) {
    if (r.execution.log.empty()) continue;
    WriteCyclesCsv(out / ("cycles_" + r.label + ".csv"), r.execution, recorder.Slip(r.label));
    ThrowIfError(WritePng(GraspForcePlot(r.execution, "grasp force, " + r.label + " (Figures 20-21)", 2, 4),
                          (out / ("grasp_forces_" + r.label + ".png")).string()));
    ThrowIfError(WritePng(ProximityPlot(r.execution, ReactiveMotionConfig{}, 0),
                          (out / ("proximity_" + r.label + ".png")).string()));
    ThrowIfError(WritePng(TrackingPlot(r.execution, 0, result.joint_names),
                          (out / ("joints_" + r.label + ".png")).string()));
  }
}

void PrintOutcomes(const nlohmann::json& j, const TaskRunResult& result, const std::filesystem::path& out) {
  std::cout << "# " << j["command"].get<std::string>() << "\n# " << MachineLine() << "\n";
  for (const TargetRecord& r : result.targets) {
    std::cout << std::left << std::setw(4) << r.label << std::right << (r.success() ? "success" : "failure");
    if (!r.success()) std::cout << " (" << ToString(r.cause) << ": " << r.message.substr(0, 160) << ")";
    std::cout << std::fixed << std::setprecision(1);
    if (!r.execution.log.empty()) std::cout << ", place error " << 1000 * r.verdict.position_error_m << " mm";
    std::cout << ", " << TurnWallSeconds(r) << " s\n";
  }
  if (!result.stopped_early.empty()) std::cout << "stopped early " << result.stopped_early << "\n";
  std::cout << j["totals"]["successes"].get<int>() << " of " << result.targets.size() << " placed; wrote "
            << out.string() << "/result.json\n";
}

}  // namespace

void RunTaskJob(RunJobOptions opt) {
  opt.task.targets = SplitCommaList(opt.targets);
  opt.task.reactive = !opt.no_reactive;
  const std::filesystem::path out(opt.out);
  std::filesystem::create_directories(out);
  GlContext gl;
  WorkspaceRecorder recorder(out, opt.video_fps);
  const TaskRunResult result = RunShelfRefill(opt.task, gl, recorder.Watch());
  recorder.Close();
  const nlohmann::json j = RunJson(opt, result, recorder);
  WriteResultJson(out / "result.json", j);
  WritePlots(out, result, recorder);
  PrintOutcomes(j, result, out);
}

}  // namespace restock
