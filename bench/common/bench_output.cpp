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

template <typename T>
std::string CommaList(const std::vector<T>& values) {
  std::ostringstream s;
  for (size_t i = 0; i < values.size(); ++i) s << (i ? "," : "") << values[i];
  return s.str();
}
template std::string CommaList(const std::vector<std::string>&);
template std::string CommaList(const std::vector<double>&);

}  // namespace restock
