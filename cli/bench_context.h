// What every benchmark prints beside its table so it can be reproduced: the command as run, the
// machine and its thread count, and the code's version.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/budget.h"

namespace restock {

/// "host NAME, N hardware threads, M OpenMP threads, restock VERSION" (VERSION from git describe when the binary was built, or
/// "unknown").
std::string MachineLine();

/// This machine's host name.
std::string HostName();

/// The code's version (git describe when the binary was built, or "unknown").
std::string RestockVersion();

/// Adds `--threads N` to a verb whose work runs OpenMP loops (depth noise, perception): N is set as
/// OpenMP's thread count when parsed, and stored in `threads` when given (for a printed command).
/// Results never depend on it (the determinism tests check), only wall times do.
void AddThreadsOption(CLI::App* verb, int* threads = nullptr);

/// Adds `--planning-queries N` and `--planning-time-s S` to a verb that plans, writing `budget`
/// (default: its queries as they are). Given alone, the wall time replaces the query budget; given
/// together, both limits apply, whichever runs out first.
void AddPlanningBudgetOptions(CLI::App* verb, BudgetSpec* budget);

/// The budget's options as they would be typed (" --planning-queries N" and/or " --planning-time-s S").
std::string PlanningBudgetArguments(const BudgetSpec& budget);

/// {"kind": ..., "queries": N, "wall_limit_seconds": S}: what result files and stores record of a budget
/// (not "wall_s": result files move measured wall times, named so, to their wall_time section).
nlohmann::json BudgetJson(const BudgetSpec& budget);

}  // namespace restock
