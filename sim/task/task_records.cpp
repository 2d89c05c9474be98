#include "sim/task/task_records.h"

#include <sstream>

namespace restock {

nlohmann::json TargetRecordJson(const TargetRecord& r) {
  nlohmann::json j = {{"label", r.label}, {"instance", r.instance}, {"outcome", r.success() ? "success" : "failure"},
                      {"cause", ToString(r.cause)}, {"message", r.message}, {"fitness", r.fitness},
                      {"within_reach", r.within_reach},
                      {"stop", ToString(r.execution.stop)}, {"touchdown_s", r.execution.touchdown_s},
                      {"place_point_base", {r.place_point_B.x(), r.place_point_B.y(), r.place_point_B.z()}},
                      {"grasp_rule", r.grasp_rule},
                      {"slip_mm", r.slip_mm}, {"slip_deg", r.slip_deg},
                      {"peak_press_n", r.peak_press.force_n}, {"peak_press_pair", r.peak_press.pair}};
  if (r.perceived_error)
    j["pose_error_at_grasp"] = {{"trans_mm", 1000 * r.perceived_error->trans_m}, {"rot_deg", r.perceived_error->rot_deg},
                                {"yaw_deg", r.perceived_error->yaw_deg}, {"tilt_deg", r.perceived_error->tilt_deg}};
  const PlacementVerdict& v = r.verdict;
  j["pose_error_at_place"] = {{"position_mm", 1000 * v.position_error_m}, {"tilt_deg", v.tilt_deg},
                              {"height_above_board_mm", 1000 * v.height_above_board_m},
                              {"failed_check", v.failed}, {"max_other_moved_mm", 1000 * v.max_other_moved_m},
                              {"most_moved", v.most_moved}};
  if (!r.stale_judge.empty()) j["stale_judge"] = r.stale_judge;
  if (!r.first_other_moved.instance.empty())
    j["first_other_moved"] = {{"instance", r.first_other_moved.instance}, {"phase", r.first_other_moved.phase},
                              {"into_phase_s", r.first_other_moved.into_phase_s},
                              {"last_touched_by", r.first_other_moved.last_touched_by},
                              {"sim_t_s", r.first_other_moved.sim_t_s}};
  if (!r.earlier_attempts.empty()) {
    nlohmann::json earlier = nlohmann::json::array();
    for (const EarlierAttempt& a : r.earlier_attempts) earlier.push_back({{"cause", ToString(a.cause)}, {"message", a.message}});
    j["earlier_attempts"] = earlier;
  }
  j["planning"] = {{"calls", r.planning.calls}, {"failed", r.planning.failed}, {"queries", r.planning.queries},
                   {"iterations", r.planning.iterations}};
  nlohmann::json times = nlohmann::json::object();
  for (const StageTime& t : r.times) times[t.stage] = {{"wall_s", t.wall_s}, {"sim_s", t.sim_s}};
  j["times"] = times;
  return j;
}

nlohmann::json RandomizationJson(const RandomizationDraw& d) {
  if (!d.applied) return {{"applied", false}};
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json products = nlohmann::json::array();
  for (const auto& p : d.products)
    products.push_back({{"instance", p.instance}, {"mass_scale", p.mass_scale}, {"friction_scale", p.friction_scale},
                        {"com_offset_m", {p.com_offset_m.x(), p.com_offset_m.y()}}});
  return {{"applied", true}, {"products", products}, {"pad_friction", d.pad_friction},
          {"depth_noise_scale", d.depth_noise_scale}, {"tray_camera_mount_translation_m", vec(d.camera_translation_m)},
          {"tray_camera_mount_rotation_deg", vec(d.camera_rotation_deg)}, {"lighting", d.lighting},
          {"initial_joint_offset_deg", d.initial_joint_offset_deg}, {"stock_offset_m", d.stock_offset_m}};
}

nlohmann::json FaultsJson(const TaskRunResult& r) {
  nlohmann::json fired = nlohmann::json::array();
  for (const FiredFault& f : r.faults_fired)
    fired.push_back({{"kind", f.kind}, {"target", f.target}, {"phase", f.phase}, {"at_s", f.at_s}, {"detail", f.detail}});
  return {{"fired", fired}, {"never_fired", r.faults_unfired}};
}

nlohmann::json SceneRecordJson(const TaskRunResult& result) {
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetRecord& r : result.targets) targets.push_back(TargetRecordJson(r));
  return {{"seed", result.seed}, {"tray_draw", {{"draw", result.layout_draw}, {"rejected", result.rejected_draws}}},
          {"randomization", RandomizationJson(result.randomization)}, {"faults", FaultsJson(result)},
          {"targets", targets}};
}

double TurnWallSeconds(const TargetRecord& r) {
  double wall = 0;
  for (const StageTime& t : r.times) wall += t.wall_s;
  return wall;
}

std::string OutcomeLine(const TaskRunResult& result) {
  std::string line;
  for (const TargetRecord& r : result.targets) line += " " + r.label + " " + ToString(r.cause);
  return line;
}

}  // namespace restock
