#include "bench/common/bench_output.h"

#include <sstream>

#include "batch/build_info.h"

namespace restock {

void PrintBenchHeader(std::ostream& out, const std::string& command, const std::string& setting,
                      const std::vector<std::string>& notes) {
  out << "# " << command << "\n";
  for (const auto& n : notes) out << "# " << n << "\n";
  out << "# " << MachineLine() << (setting.empty() ? "" : "; " + setting) << "\n";
}

nlohmann::json BenchSummary(const std::string& command) {
  nlohmann::json j;
  j["command"] = command;
  j["machine"] = MachineLine();
  return j;
}

std::string PlanningBudgetArguments(const BudgetSpec& budget) {
  std::ostringstream args;
  if (budget.queries > 0) args << " --planning-queries " << budget.queries;
  if (budget.wall_s > 0) args << " --planning-time-s " << budget.wall_s;
  return args.str();
}

std::string NonDefaultArgument(const std::string& option, double value, double default_value) {
  if (value == default_value) return "";
  std::ostringstream args;
  args << " --" << option << " " << value;
  return args.str();
}

}  // namespace restock
