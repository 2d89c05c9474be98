// `restock recognize`: its options, for bench/jobs/recognize_job.h, which does the work.
#include <memory>

#include "bench/jobs/recognize_job.h"
#include "cli/common_options.h"
#include "cli/verbs.h"
#include "sim/scenario/repository_root.h"

namespace restock {

void AddRecognizeVerb(CLI::App& app) {
  auto opt = std::make_shared<RecognizeJobOptions>();
  opt->scenario = RepositoryRoot() + "/scenes/default.yaml";
  auto* verb = app.add_subcommand("recognize", "Recognize and 6D-localize a target product with the hybrid pipeline");
  verb->add_option("--scenario", opt->scenario, "Scenario YAML file (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--seed", opt->seed, "Override the scenario's seed");
  AddThreadsOption(verb);
  verb->add_option("--target", opt->target, "Label of the product to find")->required();
  verb->add_option("--method", opt->method, "OPRANSAC implementation: fast (default) | paper");
  verb->add_option("--config", opt->config, "Pipeline parameters YAML (default: built-in, docs/perception.md)")
      ->check(CLI::ExistingFile);
  verb->add_option("--out", opt->out, "Folder to write result.json and pictures into")->required();
  verb->add_option("--cloud", opt->cloud, "A recorded point cloud (PCD, metres, any PCL point type) instead of a "
                                          "simulated scene; its camera frame serves as the base frame")
      ->check(CLI::ExistingFile);
  verb->add_option("--models", opt->models, "With --cloud: PC-models (PCD) or meshes (STL, OBJ, PLY), or folders of "
                                            "them; a model's label is its file name without the extension");
  verb->callback([opt] { RunRecognizeJob(*opt); });
}

}  // namespace restock
