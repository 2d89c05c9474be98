// Runs `restock serve` as a user would.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::FreshTempDir;
using restock::testing::RunRestock;
using restock::testing::Slurp;

// `restock serve` binds its three ports, says where, and ends after --duration-s with its counts.
TEST(ServeVerbTest, ServesOnThreePortsAndReportsItsCounts) {
  const fs::path dir = FreshTempDir("restock_serve_verb_test");
  const std::string log = dir.string() + ".log";
  ASSERT_EQ(RunRestock("serve --port 50330 --duration-s 1", log), 0) << Slurp(log);
  const std::string out = Slurp(log);
  EXPECT_NE(out.find("motion 127.0.0.1:50330, state 50331, sensors 50332"), std::string::npos) << out;
  EXPECT_NE(out.find("0 points executed, 0 refused, 0 watchdog stops"), std::string::npos) << out;
  EXPECT_EQ(RunRestock("serve --port 65534", log), 105) << Slurp(log);  // CLI11 ValidationError: state and sensors need +2
}

}  // namespace
