#include "core/viz/execution_plots.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace restock {

Image GraspForcePlot(const ExecutionResult& e, const std::string& title, int first_phase, int last_phase) {
  Series grip{"grasp force command [N]", {}, {}, {30, 90, 220}}, fn{"normal force, mean of pads [N]", {}, {}, {20, 160, 80}};
  Series ft{"tangential force, larger pad [N]", {}, {}, {220, 50, 40}},
      tau{"torsional moment, larger pad [N cm]", {}, {}, {230, 170, 20}};
  for (const ExecutionSample& s : e.log) {
    if (s.phase < first_phase || s.phase > last_phase) continue;
    for (Series* x : {&grip, &fn, &ft, &tau}) x->x.push_back(s.t_s);
    grip.y.push_back(s.grip_command_n);
    fn.y.push_back(0.5 * (s.normal_n[0] + s.normal_n[1]));
    ft.y.push_back(std::max(s.tangential_n[0], s.tangential_n[1]));
    tau.y.push_back(100 * std::max(std::fabs(s.torsion_nm[0]), std::fabs(s.torsion_nm[1])));
  }
  return LineChart({grip, fn, ft, tau}, title, "time [s]", "force [N], moment [N cm]");
}

Image ProximityPlot(const ExecutionResult& e, const ReactiveMotionConfig& c, int first_phase) {
  const std::array<Rgb, 4> colours = {Rgb{30, 90, 220}, Rgb{20, 160, 80}, Rgb{220, 50, 40}, Rgb{150, 90, 200}};
  std::vector<Series> series;
  for (int i = 0; i < 4; ++i) {
    Series s{"d" + std::to_string(i + 1) + " [mm]", {}, {}, colours[i]};
    Series lo{"d_m" + std::to_string(i + 1), {}, {}, colours[i]}, hi{"d_M" + std::to_string(i + 1), {}, {}, colours[i]};
    for (const ExecutionSample& x : e.log) {
      if (x.phase < first_phase) continue;
      s.x.push_back(x.t_s);
      s.y.push_back(1000 * x.proximity_m[i]);
    }
    lo.x = hi.x = {s.x.empty() ? 0 : s.x.front(), s.x.empty() ? 1 : s.x.back()};
    lo.y = {1000 * c.triggers[i].on_m, 1000 * c.triggers[i].on_m};
    hi.y = {1000 * c.triggers[i].off_m, 1000 * c.triggers[i].off_m};
    series.push_back(s);
    series.push_back(lo);
    series.push_back(hi);
  }
  return LineChart(series, "proximity distances with d_m and d_M (Figure 22b)", "time [s]", "distance [mm]");
}

Image TrackingPlot(const ExecutionResult& e, int first_phase, const std::vector<std::string>& joint_names) {
  std::string names[3];
  for (int j = 0; j < 3; ++j)
    names[j] = j < static_cast<int>(joint_names.size()) ? joint_names[j] : "joint " + std::to_string(j + 1);
  const std::array<Rgb, 3> colours = {Rgb{30, 90, 220}, Rgb{20, 160, 80}, Rgb{220, 50, 40}};
  std::vector<Series> series;
  for (int j = 0; j < 3; ++j) {
    Series planned{names[j] + " planned", {}, {}, Rgb{150, 150, 150}};
    Series actual{names[j] + " actual", {}, {}, colours[j]};
    for (const ExecutionSample& x : e.log) {
      if (x.phase < first_phase || x.q_planned.size() < 3) continue;
      planned.x.push_back(x.t_s);
      planned.y.push_back(x.q_planned[j]);
      actual.x.push_back(x.t_s);
      actual.y.push_back(x.q_measured[j]);
    }
    series.push_back(planned);
    series.push_back(actual);
  }
  return LineChart(series, "planned and actual joints S, L, E (Figure 23)", "time [s]", "q [rad]");
}

}  // namespace restock
