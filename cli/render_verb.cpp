// `restock render`: its options, for bench/jobs/render_job.h, which does the work.
#include <memory>

#include "bench/jobs/render_job.h"
#include "cli/common_options.h"
#include "cli/verbs.h"
#include "sim/scenario/repository_root.h"

namespace restock {

void AddRenderVerb(CLI::App& app) {
  // The options live as long as the callback that reads them.
  auto opt_ptr = std::make_shared<RenderJobOptions>();
  RenderJobOptions& opt = *opt_ptr;
  opt.scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand(
      "render", "Build a scenario's world and write pictures of what its sensors see: colour, "
                "depth (colour-mapped, with a scale bar), ground-truth segmentation, the tray point "
                "cloud in the robot frame, the proximity rays; point clouds as PCD; scene.json with "
                "true product poses and camera intrinsics/extrinsics");
  verb->add_option("--scenario", opt.scenario, "Scenario YAML file (default: scenes/default.yaml)")
      ->check(CLI::ExistingFile);
  verb->add_option("--seed", opt.seed, "Override the scenario's seed (placement and sensor noise)");
  AddThreadsOption(verb);
  verb->add_option("--out", opt.out, "Folder to write into (created)")->required();
  verb->add_option("--settle", opt.settle_s, "Seconds of physics before capturing, so products rest (default 0.5)")
      ->check(CLI::Range(0.0, 10.0));
  verb->callback([opt_ptr] { RunRenderJob(*opt_ptr); });
}

}  // namespace restock
