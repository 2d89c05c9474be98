// What every benchmark prints and records beside its table, so that it can be reproduced: the
// command as it would be typed, the machine with its thread counts, and the code's version.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/budget.h"

namespace restock {

/// Prints "# COMMAND", a "# NOTE" line per note, then "# MACHINE; SETTING" (batch/build_info.h).
void PrintBenchHeader(std::ostream& out, const std::string& command, const std::string& setting,
                      const std::vector<std::string>& notes = {});

/// {"command": COMMAND, "machine": MACHINE}: where a benchmark's JSON summary starts.
nlohmann::json BenchSummary(const std::string& command);

/// The budget's options as they would be typed (" --planning-queries N" and/or " --planning-time-s S").
std::string PlanningBudgetArguments(const BudgetSpec& budget);

/// " --OPTION VALUE" as typed when `value` is not the option's default, else "".
std::string NonDefaultArgument(const std::string& option, double value, double default_value);

}  // namespace restock
