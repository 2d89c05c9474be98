// `restock run`: its options, for bench/jobs/run_job.h, which does the work.
#include <memory>

#include "bench/jobs/run_job.h"
#include "cli/common_options.h"
#include "cli/verbs.h"
#include "sim/scenario/repository_root.h"

namespace restock {

void AddRunVerb(CLI::App& app) {
  auto opt = std::make_shared<RunJobOptions>();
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
  verb->add_option("--retries", opt->task.retries, "Rounds that try again, after the others, each target whose turn "
                                                   "ended before anything moved (default 1; 0: none)")
      ->check(CLI::Range(0, 5));
  AddCarryTiltOption(verb, &opt->task.carry_tilt_deg);
  AddPlanningBudgetOptions(verb, &opt->task.planning_budget);
  AddThreadsOption(verb, &opt->threads);
  verb->add_option("--video-fps", opt->video_fps, "Frames per simulated second of run.mp4, the workspace camera's "
                                                  "view of every executed motion (default 5; 0: no video)")
      ->check(CLI::Range(0, 50));
  verb->add_option("--backend", opt->task.backend,
                   "sim (default: the simulator in this process) or remote://HOST:PORT (restock serve, or a cell; docs/backend.md)");
  verb->add_option("--out", opt->out, "Folder for result.json and the pictures")->required();
  verb->callback([opt] { RunTaskJob(*opt); });
}

}  // namespace restock
