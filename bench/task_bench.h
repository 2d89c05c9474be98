// `restock bench task`: the paper's Table 10. Seeded scenes of the whole task (sim/task/task_run.h),
// every target's outcome and cause counted per product, wall time per placement and the robot's
// cycle time. The scenes run in this process one after another, or as the jobs of a resumable
// batch (batch/) with several workers.
#pragma once

#include <cstdint>
#include <string>

#include "core/planning/joint_planners.h"
#include "sim/task/planning_scene.h"

namespace restock {

/// The benchmark's options, as `restock bench task` parses them.
struct TaskBenchOptions {
  std::string scenario;  // default: scenes/bench_task.yaml
  std::string targets = "E,F,I,K";
  int scenes = 20;
  uint64_t seed = 1;  // the first scene's
  int threads = 0;    // as given to --threads (0: every hardware thread); only for the printed command
  BudgetSpec planning_budget = JointPlannerOptions{}.budget;
  double carry_tilt_deg = kCarriedTiltDeg;  // the planned carry's bound off upright (180: none)
  std::string backend = "sim";  // or remote://HOST:PORT, a served cell of one scene
  std::string json;  // the summary as one JSON object
  std::string out;   // runs.jsonl and store.sqlite
  int workers = 0;   // > 0: the scenes run as `restock run` jobs of a batch in `out`, this many at
                     // once, each on one thread; the same command on the same folder resumes it
  double job_timeout_s = 0;  // with workers: a scene's wall-time limit (0: none)
};

/// Runs the scenes, prints Table 10 and writes what the options ask for.
void RunTaskBench(TaskBenchOptions options);

}  // namespace restock
