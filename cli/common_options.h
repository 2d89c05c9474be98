// Options several verbs share: the thread count and the planning budget.
#pragma once

#include <CLI/CLI.hpp>

#include "core/common/budget.h"

namespace restock {

/// Adds `--threads N` to a verb whose work runs OpenMP loops (depth noise, perception): N is set as
/// OpenMP's thread count when parsed, and stored in `threads` when given (for a printed command).
/// Results never depend on it (the determinism tests check), only wall times do.
void AddThreadsOption(CLI::App* verb, int* threads = nullptr);

/// Adds `--planning-queries N` and `--planning-time-s S` to a verb that plans, writing `budget`
/// (default: its queries as they are). Given alone, the wall time replaces the query budget; given
/// together, both limits apply, whichever runs out first.
void AddPlanningBudgetOptions(CLI::App* verb, BudgetSpec* budget);

/// Adds `--carry-tilt-deg D` to a verb that runs the whole task: how far the planned carry may
/// lean the product off upright (default: the task's own bound; 180: none).
void AddCarryTiltOption(CLI::App* verb, double* carry_tilt_deg);

}  // namespace restock
