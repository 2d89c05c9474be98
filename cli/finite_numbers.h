// CLI arguments are checked at the door: a number option never takes NaN or an infinity.
#pragma once

#include <CLI/CLI.hpp>

namespace restock {

/// Adds a check to every floating-point option of `app` and of its subcommands, at any depth:
/// a value that is not a finite number ("nan", "inf", "1e999") is refused, naming the option.
/// Call once, after every verb is registered.
void RejectNonFiniteNumbers(CLI::App& app);

}  // namespace restock
