#include "cli/bench_context.h"

#include <omp.h>
#include <unistd.h>

#include <sstream>
#include <thread>

#include "restock_version.h"  // generated at build time (CMakeLists.txt)

namespace restock {

std::string RestockVersion() { return RESTOCK_VERSION; }

std::string HostName() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return host;
}

std::string MachineLine() {
  const char* version = RESTOCK_VERSION;
  return "host " + HostName() + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " +
         std::to_string(omp_get_max_threads()) + " OpenMP threads, restock " + version;
}

void AddThreadsOption(CLI::App* verb, int* threads) {
  verb->add_option_function<int>(
          "--threads",
          [threads](int n) {
            if (threads) *threads = n;
            omp_set_num_threads(n);
          },
          "OpenMP threads (default: every hardware thread); only wall times depend on it")
      ->check(CLI::Range(1, 256));
}

void AddPlanningBudgetOptions(CLI::App* verb, BudgetSpec* budget) {
  auto* queries = verb->add_option("--planning-queries", budget->queries,
                                   "Collision queries per planner call (default " + std::to_string(budget->queries) +
                                       "): the same outcome on any machine")
                      ->check(CLI::PositiveNumber);
  auto* wall = verb->add_option("--planning-time-s", budget->wall_s,
                                "Wall time per planner call instead (with --planning-queries: whichever runs out "
                                "first); a call cut short by it depends on the machine's speed")
                   ->check(CLI::PositiveNumber);
  // A wall time given alone is the only limit; the parse callback runs once every option is read.
  verb->parse_complete_callback([budget, queries, wall] {
    if (wall->count() > 0 && queries->count() == 0) budget->queries = 0;
  });
}

std::string PlanningBudgetArguments(const BudgetSpec& budget) {
  std::ostringstream args;
  if (budget.queries > 0) args << " --planning-queries " << budget.queries;
  if (budget.wall_s > 0) args << " --planning-time-s " << budget.wall_s;
  return args.str();
}

nlohmann::json BudgetJson(const BudgetSpec& budget) {
  return {{"kind", budget.Kind()}, {"queries", budget.queries}, {"wall_limit_seconds", budget.wall_s}};
}

}  // namespace restock
