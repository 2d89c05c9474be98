// `restock plan`: its options, for bench/jobs/plan_job.h, which does the work.
#include <memory>

#include "bench/jobs/plan_job.h"
#include "cli/common_options.h"
#include "cli/verbs.h"
#include "sim/scenario/repository_root.h"

namespace restock {

void AddPlanVerb(CLI::App& app) {
  auto opt = std::make_shared<PlanJobOptions>();
  opt->scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand("plan", "Plan the five task phases (pre-grasp, grasp, manipulation, release, "
                                          "retreat) for a target product from its perceived pose to the shelf");
  verb->add_option("--scenario", opt->scenario, "Scenario YAML file (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--seed", opt->seed, "Override the scenario's seed");
  AddThreadsOption(verb);
  verb->add_option("--target", opt->target, "Label of the tray product to move")->required();
  verb->add_option("--planner", opt->planner, "STOMP (default) or an OMPL planner: BKPIECE, EST, KPIECE, LBKPIECE, "
                                              "PRM, PRMstar, RRTConnect, RRT, RRTstar, SBL, TRRT");
  verb->add_option("--method", opt->method, "OPRANSAC implementation for the perception: fast (default) | paper")
      ->check(CLI::IsMember({"fast", "paper"}));
  AddPlanningBudgetOptions(verb, &opt->planning_budget);
  verb->add_option("--board", opt->board, "Shelf board to place on (0 is the lowest; default 1)");
  verb->add_option("--place-y", opt->place_y, "Place at this y on the board [m] (default: where `restock run` puts the target, its place in the row)");
  verb->add_option("--out", opt->out, "Folder to write trajectory.csv, joints.png, scene_path.png, plan.json")
      ->required();
  verb->add_option("--backend", opt->backend,
                   "sim (default: the simulator in this process) or remote://HOST:PORT (restock serve, or a cell; docs/backend.md)");
  verb->callback([opt] { RunPlanJob(*opt); });
}

}  // namespace restock
