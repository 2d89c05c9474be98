#include "core/viz/execution_plots.h"

#include <gtest/gtest.h>

namespace restock {
namespace {

int CountColour(const Image& img, Rgb c) {
  int n = 0;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) n += img.Get(u, v) == c;
  return n;
}

// A log of 100 cycles: phases 0 and 1 idle, phase 2 with a rising grip and a turning joint.
ExecutionResult SyntheticLog() {
  ExecutionResult e;
  for (int k = 0; k < 100; ++k) {
    ExecutionSample s;
    s.t_s = 0.02 * k;
    s.phase = k / 40;
    s.grip_command_n = s.phase == 2 ? 0.5 * (k - 80) : 0;
    s.normal_n = {0.5 * s.grip_command_n, 0.5 * s.grip_command_n};  // apart from the grip's curve
    s.q_planned = s.q_measured = VecX::Zero(7);
    for (int j = 0; j < 7 && s.phase == 2; ++j) s.q_measured[j] = s.q_planned[j] = 0.01 * k * (j + 1);
    s.proximity_m = {0.3, 0.3, 0.3, 0.3};
    e.log.push_back(s);
  }
  return e;
}

// The phase window decides what is drawn: the grip curve (its colour beyond the legend's swatch)
// appears for phase 2 and not for phases 0-1, where it is flat at zero on the axis.
TEST(ExecutionPlotsTest, OnlyTheChosenPhasesAreDrawn) {
  const ExecutionResult e = SyntheticLog();
  const Rgb grip_colour{30, 90, 220};
  const Image with = GraspForcePlot(e, "phase 2", 2, 2);
  const Image without = GraspForcePlot(e, "phases 0-1", 0, 1);
  EXPECT_EQ(with.width, 1100);
  EXPECT_EQ(with.height, 600);
  EXPECT_GT(CountColour(with, grip_colour), CountColour(without, grip_colour) + 100);
  const Image joints = TrackingPlot(e, 2);
  EXPECT_GT(CountColour(joints, Rgb{30, 90, 220}), 100);  // S actual over the chosen phase
  const Image prox = ProximityPlot(e, ReactiveMotionConfig{}, 0);
  EXPECT_EQ(prox.width, 1100);
}

}  // namespace
}  // namespace restock
