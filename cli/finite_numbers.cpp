#include "cli/finite_numbers.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace restock {
namespace {

// CLI11 parses "nan" and "inf" into doubles, and its Range checks let NaN through.
std::string CheckFinite(std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return "";  // not a number at all: CLI11's own conversion names it
  if (!std::isfinite(v) || errno == ERANGE) return "'" + text + "' is not a finite number";
  return "";
}

}  // namespace

void RejectNonFiniteNumbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options())
    if (opt->get_type_name().rfind("FLOAT", 0) == 0) opt->check(CLI::Validator(CheckFinite, ""));
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) RejectNonFiniteNumbers(*sub);
}

}  // namespace restock
