// CLI arguments at the door: NaN and infinities are refused for every number option, naming it,
// before the verb does any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::RunRestock;
using restock::testing::Slurp;

TEST(FiniteNumbersTest, NanAndInfinityAreRefusedNamingTheOption) {
  const fs::path log = fs::temp_directory_path() / "restock_finite_numbers.log";
  const fs::path out = fs::temp_directory_path() / "restock_finite_numbers_out";
  // Options of several verbs, one of them a list, one nested under `bench`.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bench planning --margin nan", "--margin: 'nan' is not a finite number"},
      {"bench planning --budgets 0.1,inf", "--budgets: 'inf' is not a finite number"},
      {"plan --target F --place-y -inf", "--place-y: '-inf' is not a finite number"},
      {"render --settle NaN", "--settle"},
      {"batch run --verb probe --seeds 1:2 --timeout-s nan", "--timeout-s: 'nan' is not a finite number"},
      {"batch run --verb probe --seeds 1:2 --timeout-s 1e999", "1e999"},  // CLI11's range check names it first
  };
  for (const auto& [args, expected] : cases) {
    EXPECT_NE(RunRestock(args + " --out " + out.string(), log), 0) << args;
    EXPECT_NE(Slurp(log).find(expected), std::string::npos) << args << ": " << Slurp(log);
    EXPECT_FALSE(fs::exists(out)) << args << " ran before refusing";
  }
}

}  // namespace
