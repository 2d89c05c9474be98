#include "cli/task_records.h"

#include <sstream>

namespace restock {

nlohmann::json TargetRecordJson(const TargetRecord& r) {
  nlohmann::json j = {{"label", r.label}, {"instance", r.instance}, {"outcome", r.success() ? "success" : "failure"},
                      {"cause", ToString(r.cause)}, {"message", r.message}, {"fitness", r.fitness},
                      {"stop", ToString(r.execution.stop)},
                      {"place_point_base", {r.place_point_B.x(), r.place_point_B.y(), r.place_point_B.z()}},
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
  nlohmann::json times = nlohmann::json::object();
  for (const StageTime& t : r.times) times[t.stage] = {{"wall_s", t.wall_s}, {"sim_s", t.sim_s}};
  j["times"] = times;
  return j;
}

std::vector<std::string> TargetList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

double TurnWallSeconds(const TargetRecord& r) {
  double wall = 0;
  for (const StageTime& t : r.times) wall += t.wall_s;
  return wall;
}

}  // namespace restock
