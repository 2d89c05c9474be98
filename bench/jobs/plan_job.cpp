#include "bench/jobs/plan_job.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "batch/result_json.h"
#include "core/viz/charts.h"
#include "sim/sensors/scene_decorations.h"
#include "sim/task/planning_scene.h"
#include "sim/task/planning_setup.h"
#include "sim/task/scene_draw.h"

namespace restock {
namespace {

const std::array<Rgb, 5> kPhaseColours = {Rgb{30, 120, 220}, Rgb{20, 170, 80}, Rgb{230, 140, 20}, Rgb{200, 40, 40},
                                          Rgb{140, 60, 200}};

// time_s, phase, then each joint's position, velocity and acceleration.
void WriteTrajectoryCsv(const std::filesystem::path& path, const TaskPlan& plan, const TimedTaskPlan& timed,
                        const SerialChain& chain) {
  std::ofstream f(path);
  if (!f) ThrowInvalid("cannot write '" + path.string() + "'");
  f << "time_s,phase";
  for (const char* kind : {"q", "qd", "qdd"})
    for (const auto& j : chain.joints) f << "," << kind << "_" << j.name;
  f << "\n" << std::setprecision(9);
  const SampledTrajectory& s = timed.samples;
  for (size_t k = 0; k < s.q.size(); ++k) {
    f << k * s.period_s << "," << plan.phases[timed.phase_of_sample[k]].name;
    for (const auto* v : {&s.q[k], &s.qd[k], &s.qdd[k]})
      for (int j = 0; j < v->size(); ++j) f << "," << (*v)[j];
    f << "\n";
  }
}

// Joint positions over time, the phase boundaries marked.
Image JointPlot(const TaskPlan& plan, const TimedTaskPlan& timed, const SerialChain& chain) {
  std::vector<Series> series(chain.dof());
  for (int j = 0; j < chain.dof(); ++j) {
    series[j].name = chain.joints[j].name;
    series[j].colour = LabelColour(j + 1);
  }
  std::vector<VerticalMark> marks;
  const SampledTrajectory& s = timed.samples;
  for (size_t k = 0; k < s.q.size(); ++k) {
    for (int j = 0; j < chain.dof(); ++j) {
      series[j].x.push_back(k * s.period_s);
      series[j].y.push_back(s.q[k][j]);
    }
    if (k == 0 || timed.phase_of_sample[k] != timed.phase_of_sample[k - 1])
      marks.push_back({k * s.period_s, plan.phases[timed.phase_of_sample[k]].name});
  }
  return LineChart(series, "joint positions at 50 Hz", "time [s]", "q [rad]", marks);
}

// The scene from the side with the arm at the grasp, the TCP's path coloured by phase.
Image PathPicture(World& world, Renderer& renderer, const TaskPlan& plan, const TimedTaskPlan& timed,
                  const SerialChain& chain, int tcp, const Vec3& place_B) {
  const VecX q_before = ArmJoints(world);
  ShowArmAt(world, plan.phases[1].waypoints.back());
  std::vector<Vec3> path;
  for (const auto& q : timed.samples.q) path.push_back(ForwardKinematics(chain, q, tcp).translation());
  auto decorate = [&](mjvScene& scene) {
    for (size_t k = 1; k < path.size(); ++k) {
      const Rgb c = kPhaseColours[timed.phase_of_sample[k] % kPhaseColours.size()];
      AddSegment(scene, path[k - 1], path[k], {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1}, 0.004);
    }
    AddMarker(scene, plan.grasp.X_BG.translation(), {0.1f, 0.8f, 0.2f, 1}, 0.012);
    AddMarker(scene, place_B, {0.9f, 0.1f, 0.1f, 1}, 0.012);
  };
  Image img = renderer.RenderColourFrom(Vec3(0.35, -1.75, 1.0), Vec3(0.0, 0.0, -0.1), 1280, 720, decorate);
  ShowArmAt(world, q_before);
  DrawText(img, 10, 10, "TCP path by phase; green: grasp point, red: place point", {255, 255, 255}, 2);
  for (size_t k = 0; k < plan.phases.size(); ++k)
    DrawText(img, 10, 36 + 20 * static_cast<int>(k), plan.phases[k].name, kPhaseColours[k % kPhaseColours.size()], 2);
  return img;
}

nlohmann::json VecJson(const VecX& q) { return std::vector<double>(q.data(), q.data() + q.size()); }

// An answer without a plan (the target not recognized, no grasp or path found): plan.json says
// so, so a batch records it as a failed trial with its cause, and the verb exits with the error.
[[noreturn]] void FailPlan(const PlanJobOptions& opt, uint64_t seed, const std::string& cause, const Error& error,
                           std::chrono::steady_clock::time_point t0) {
  nlohmann::json j = {{"scenario", opt.scenario}, {"seed", seed}, {"target", opt.target}, {"planner", opt.planner}, {"backend", opt.backend},
                      {"planning_budget", BudgetJson(opt.planning_budget)},
                      {"perception", {{"method", opt.method}}}, {"planned", false}, {"cause", cause},
                      {"message", error.message},
                      {"total_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  std::filesystem::create_directories(opt.out);
  WriteResultJson(std::filesystem::path(opt.out) / "plan.json", j);
  throw RestockError(error);
}

// The plan of the five phases, timed, with what plan.json and the printout report of it.
struct PlannedTask {
  TaskPlan plan;
  TimedTaskPlan timed;
  std::vector<double> clearances;  // per phase, from the planning scene
  Vec3 place_B = Vec3::Zero();
  double plan_s = 0;  // wall seconds of PlanTask
};

// Where `restock run` puts `label`: its place in the row of the scenario's default targets (its
// own row when it is not one of them), so that `plan` plans the place `run` will.
Expected<Vec3> RunsPlace(const World& world, int board, const std::string& label) {
  const Scenario& s = world.scenario();
  std::vector<std::string> labels = DefaultTargets(s);
  if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels = {label};
  std::vector<const ProductSpec*> specs;
  for (const std::string& l : labels) {
    const auto p = std::find_if(s.tray.begin(), s.tray.end(), [&](const ProductPlacement& t) { return t.label == l; });
    if (p == s.tray.end()) return MakeError(ErrorCode::kNotFound, "'" + l + "' is not on the tray of '" + s.file + "'");
    specs.push_back(&SpecOf(*p, s.catalogs));
  }
  const auto row = RowPlaces(world, board, specs);
  return row[std::find(labels.begin(), labels.end(), label) - labels.begin()];
}

// Recognised target to timed plan; a missing plan goes through FailPlan.
PlannedTask PlanRecognizedTarget(const PlanJobOptions& opt, PlanningSetup& setup,
                                 std::chrono::steady_clock::time_point t0) {
  if (!setup.recognition.recognized)
    FailPlan(opt, setup.seed, "not_recognized",
             MakeError(ErrorCode::kNotFound, "target '" + opt.target + "' was not recognized on the tray (best "
                                             "fitness " + std::to_string(setup.recognition.fitness) + ")"), t0);
  const SerialChain& chain = setup.collision().chain();
  const ProductSpec& spec = *setup.target_spec;
  auto place = opt.place_y ? ShelfPlacePoint(setup.world(), opt.board, spec.FootprintRadius() + kPlaceSideClearance,
                                             opt.place_y, kPlaceDepth)
                           : RunsPlace(setup.world(), opt.board, opt.target);
  if (!place.ok()) throw RestockError(place.error());

  auto planner = MakeJointPlanner(opt.planner, setup.collision(), TaskPlannerOptions(setup.seed, opt.planning_budget));
  if (!planner.ok()) throw RestockError(planner.error());
  // The run's request and timing (sim/task/planning_scene.h): `plan` shows what `run` executes.
  const TaskRequest request =
      ShelfTaskRequest(setup.world(), chain, spec, setup.X_BO_perceived, place.value(), setup.q_start);
  const auto t_plan = std::chrono::steady_clock::now();
  auto plan = PlanTask(setup.collision(), request, planner.value());
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_plan).count();
  if (!plan.ok()) {
    const bool no_grasp = plan.error().message.find("grasp planner:") != std::string::npos;
    FailPlan(opt, setup.seed, no_grasp ? "no_grasp" : "no_plan",
             MakeError(plan.error().code, "plan for '" + opt.target + "' with " + opt.planner + ": " +
                                              plan.error().message), t0);
  }
  auto timed = TimeShelfTask(chain, spec, plan.value(), request.tcp_frame, setup.robot().Info().gripper_max_force_n);
  if (!timed.ok()) throw RestockError(timed.error());
  const std::vector<double> clearances = PhaseClearances(setup.collision(), plan.value());
  return {std::move(plan).value(), std::move(timed).value(), clearances, place.value(), plan_s};
}

// Each phase: its timing, length, clearance, jerk and waypoints.
nlohmann::json PhasesJson(const PlannedTask& p) {
  double start = 0;
  nlohmann::json phases = nlohmann::json::array();
  for (size_t k = 0; k < p.plan.phases.size(); ++k) {
    const TaskPhase& phase = p.plan.phases[k];
    const double duration = p.timed.phases[k].duration();
    const JerkStats jerk = MeasureJerk(p.timed.phases[k]);
    nlohmann::json waypoints = nlohmann::json::array();
    for (const auto& q : phase.waypoints) waypoints.push_back(VecJson(q));
    phases.push_back({{"name", phase.name}, {"carrying", phase.carrying}, {"start_s", start}, {"duration_s", duration},
                      {"slowdown", p.timed.slowdowns[k]},  // for the grasp to hold the product
                      {"path_length_rad", JointPathLength(phase.waypoints)}, {"min_clearance_m", p.clearances[k]},
                      {"jerk_mean", jerk.mean}, {"jerk_max", jerk.max}, {"waypoints", waypoints}});
    start += duration;
  }
  return phases;
}

// plan.json of a found plan.
nlohmann::json PlanJson(const PlanJobOptions& opt, PlanningSetup& setup, const PlannedTask& p,
                        std::chrono::steady_clock::time_point t0) {
  nlohmann::json j;
  j["scenario"] = setup.world().scenario().file;
  j["seed"] = setup.seed;
  j["target"] = opt.target;
  j["planner"] = opt.planner;
  j["planning_budget"] = BudgetJson(opt.planning_budget);
  j["planned"] = true;
  j["backend"] = opt.backend;
  if (setup.body->remote()) j["twin_synced"] = setup.body->twin_synced();
  j["perception"] = {{"method", opt.method}, {"fitness", setup.recognition.fitness},
                     {"T_base_object", RowMajorJson(setup.X_BO_perceived.matrix())},
                     {"octomap_points", setup.octomap_points}};
  j["grasp"] = {{"rule", p.plan.grasp.rule}, {"T_base_grasp", RowMajorJson(p.plan.grasp.X_BG.matrix())}};
  j["place_point_base"] = {p.place_B.x(), p.place_B.y(), p.place_B.z()};
  j["plan_time_s"] = p.plan_s;
  j["period_s"] = p.timed.samples.period_s;
  j["samples"] = p.timed.samples.q.size();
  j["phases"] = PhasesJson(p);
  double duration = 0;
  for (const auto& phase : p.timed.phases) duration += phase.duration();
  j["duration_s"] = duration;
  j["total_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}

void PrintPlan(const PlanJobOptions& opt, const PlannedTask& p, const nlohmann::json& j) {
  std::cout << "plan for " << opt.target << " with " << opt.planner << ": " << p.plan.grasp.rule << " grasp, "
            << p.plan.phases.size() << " phases planned in " << std::fixed << std::setprecision(3) << p.plan_s
            << " s, " << j["duration_s"].get<double>() << " s of motion at 50 Hz (" << p.timed.samples.q.size()
            << " samples)\n";
  for (size_t k = 0; k < p.plan.phases.size(); ++k)
    std::cout << "  " << std::left << std::setw(13) << p.plan.phases[k].name << std::right << " duration "
              << p.timed.phases[k].duration() << " s, clearance " << p.clearances[k] * 1000 << " mm\n";
  std::cout << "wrote " << opt.out << ": trajectory.csv joints.png scene_path.png plan.json\n";
}

}  // namespace

void RunPlanJob(const PlanJobOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = CheckPlannerName(opt.planner); !s.ok()) ThrowInvalid("--planner: " + s.error().message);
  PlanningSetupOptions so;
  so.scenario = opt.scenario;
  so.seed = opt.seed;
  so.method = opt.method;
  so.backend = opt.backend;
  PlanningSetup setup = PreparePlanning(so, opt.target);
  const PlannedTask p = PlanRecognizedTarget(opt, setup, t0);
  const SerialChain& chain = setup.collision().chain();
  const int tcp = chain.FrameIndex(setup.world().robot().tcp_site).value();
  const std::filesystem::path out(opt.out);
  std::filesystem::create_directories(out);
  WriteTrajectoryCsv(out / "trajectory.csv", p.plan, p.timed, chain);
  ThrowIfError(WritePng(JointPlot(p.plan, p.timed, chain), (out / "joints.png").string()));
  ThrowIfError(WritePng(PathPicture(setup.world(), setup.renderer(), p.plan, p.timed, chain, tcp, p.place_B),
                        (out / "scene_path.png").string()));
  const nlohmann::json j = PlanJson(opt, setup, p, t0);
  WriteResultJson(out / "plan.json", j);
  PrintPlan(opt, p, j);
}

}  // namespace restock
