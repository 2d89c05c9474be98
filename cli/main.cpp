// restock: the simulation-first test harness for shelf-refilling robots. `restock --help`.
#include <iostream>

#include "cli/finite_numbers.h"
#include "cli/verbs.h"
#include "core/common/expected.h"

int main(int argc, char** argv) {
  CLI::App app{"restock: a simulation-first test harness for robots that refill supermarket shelves"};
  app.require_subcommand(1);
  restock::AddRenderVerb(app);
  restock::AddAssetsVerb(app);
  restock::AddRecognizeVerb(app);
  restock::AddPlanVerb(app);
  restock::AddRunVerb(app);
  restock::AddBenchVerb(app);
  restock::AddBatchVerb(app);
  restock::AddProbeVerb(app);
  restock::AddRegressVerb(app);
  restock::AddReportVerb(app);
  restock::AddServeVerb(app);
  restock::RejectNonFiniteNumbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Error& e) {  // parse errors, and a verb's chosen exit code
    return app.exit(e);
  } catch (const restock::RestockError& e) {
    std::cerr << "restock: error (" << restock::ToString(e.error().code) << "): " << e.what() << "\n";
    return 2;
  }
  return 0;
}
