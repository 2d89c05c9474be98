// `restock run`'s job: the whole shelf-refill task on a scenario (sim/task/task_run.h), every
// target taken from the tray and placed on the shelf in closed loop, judged from ground truth;
// result.json, the workspace camera's pictures and video, and per-target plots in `out`.
#pragma once

#include <string>

#include "sim/task/task_run.h"

namespace restock {

/// What `restock run` parses.
struct RunJobOptions {
  TaskRunOptions task;
  std::string targets;  // comma-separated; empty: every tray product the gripper spans
  bool no_reactive = false;
  int threads = 0;    // as given to --threads (0: every hardware thread); only for the recorded command
  int video_fps = 5;  // frames of the workspace camera per simulated second (0: no video)
  std::string out;
};

/// Runs the task, writes the files and prints one line per target.
void RunTaskJob(RunJobOptions options);

}  // namespace restock
