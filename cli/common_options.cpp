#include "cli/common_options.h"

#include <omp.h>

#include <sstream>
#include <string>

namespace restock {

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

void AddCarryTiltOption(CLI::App* verb, double* carry_tilt_deg) {
  std::ostringstream text;
  text << "How far the planned carry may lean the product off upright, in degrees (default " << *carry_tilt_deg
       << "; 180: no bound)";
  verb->add_option("--carry-tilt-deg", *carry_tilt_deg, text.str())->check(CLI::Range(0.0, 180.0));
}

}  // namespace restock
