// `restock bench`: the benchmarks that print the paper's tables for our world.
#include "cli/verbs.h"

namespace restock {

void AddBenchVerb(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks that print the paper's tables for our world");
  bench->require_subcommand(1);
  AddBenchRecognitionVerb(bench);
  AddBenchPlanningVerb(bench);
  AddBenchGraspVerb(bench);
  AddBenchReactiveVerb(bench);
  AddBenchTaskVerb(bench);
  AddBenchLinkVerb(bench);
}

}  // namespace restock
