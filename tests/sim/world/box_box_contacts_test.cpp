#include "sim/world/box_box_contacts.h"

#include <gtest/gtest.h>

#include "sim/sensors/ground_truth.h"
#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// Products that start at rest on the deck stay where they were put: the guard removed the
// phantom box-box contacts that kicked the spray bottle of bench_set1 seed 8 off the tray.
TEST(BoxBoxGuardTest, BenchProductsStayWhereTheyWerePlaced) {
  constexpr double kDrift_m = 0.003, kTilt_deg = 1.0;  // settling on 2 mm feet and soft contacts
  for (const char* file : {"bench_set1_easy.yaml", "bench_set2_easy.yaml", "bench_set1.yaml", "bench_set2.yaml"})
    for (uint64_t seed : {8, 1, 2, 3, 4, 5}) {
      const WorldPaths paths = DefaultWorldPaths();
      Scenario s = LoadScenario(restock::testing::SourceDir() + "/scenes/" + file, paths.assets_dir);
      OverrideSeed(s, seed);
      auto w = World::Build(std::move(s), paths);
      w->Reset();
      const auto before = TrueProductPoses(*w);
      w->Settle(0.5);
      const auto after = TrueProductPoses(*w);
      for (size_t i = 0; i < before.size(); ++i) {
        const double drift = (after[i].X_BO.translation() - before[i].X_BO.translation()).norm();
        const double tilt = std::acos(std::clamp(after[i].X_BO.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI;
        EXPECT_LT(drift, kDrift_m) << file << " seed " << seed << " " << after[i].instance;
        EXPECT_LT(tilt, kTilt_deg) << file << " seed " << seed << " " << after[i].instance;
      }
    }
}

}  // namespace
}  // namespace restock
