#include "sim/task/scene_draw.h"

#include <gtest/gtest.h>

#include "sim/task/planning_scene.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

std::string BenchTaskScene() { return testing::SourceDir() + "/scenes/bench_task.yaml"; }

// Seed 7 of the task bench draws a product first (F beside G) that no grasp can take and lift
// clear of its neighbour: that draw is rejected with its reason, and the next one that passes is
// the scene every verb runs.
TEST(SceneDrawTest, ADrawTheArmCannotWorkIsDrawnAgain) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario first = LoadScenario(BenchTaskScene(), paths.assets_dir);
  OverrideSeed(first, 7);
  const Status draw0 = CheckDrawReachable(*World::Build(first, paths));
  ASSERT_FALSE(draw0.ok());
  EXPECT_NE(draw0.error().message.find("grasp planner"), std::string::npos) << draw0.error().message;

  const Scenario resolved = LoadReachableScenario(BenchTaskScene(), 7, paths);
  ASSERT_GE(resolved.layout_draw, 1);
  ASSERT_EQ(resolved.rejected_draws.size(), static_cast<size_t>(resolved.layout_draw));
  EXPECT_EQ(resolved.rejected_draws[0], "draw 0: " + draw0.error().message);
  const auto world = World::Build(resolved, paths);
  const Status ok = CheckDrawReachable(*world);
  EXPECT_TRUE(ok.ok()) << ok.error().message;
}

// Seed 9910 of the randomised task bench draws the board's stock 2 cm along so that K's row place
// does not fit. The randomisation is redrawn with the tray (it was drawn from the seed alone, so
// all 40 tray draws failed on K's place): a later draw passes, with other stock places.
TEST(SceneDrawTest, AStockDrawThatLeavesNoRowIsDrawnAgain) {
  const WorldPaths paths = DefaultWorldPaths();
  const std::string file = testing::SourceDir() + "/scenes/bench_task_randomized.yaml";
  const Scenario resolved = LoadReachableScenario(file, 9910, paths);
  ASSERT_GE(resolved.layout_draw, 1);
  EXPECT_NE(resolved.rejected_draws[0].find("'K': shelf place: no gap on board 1"), std::string::npos)
      << resolved.rejected_draws[0];
  Scenario first = resolved;
  first.layout_draw = 0;
  const auto w0 = World::Build(first, paths), w = World::Build(resolved, paths);
  EXPECT_NE(w0->scenario().drawn.stock_offset_m, w->scenario().drawn.stock_offset_m);
  const Status ok = CheckDrawReachable(*w);
  EXPECT_TRUE(ok.ok()) << ok.error().message;
}

// A redraw moves the products; the seed's choice of labels, yaws aside, stays.
TEST(SceneDrawTest, ARedrawMovesTheTrayProductsOnly) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario a = LoadScenario(BenchTaskScene(), paths.assets_dir);
  Scenario b = a;
  b.layout_draw = 1;
  const auto wa = World::Build(a, paths), wb = World::Build(b, paths);
  const auto& ta = wa->scenario().tray;
  const auto& tb = wb->scenario().tray;
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].instance, tb[i].instance);
    EXPECT_GT((ta[i].X_BO->translation() - tb[i].X_BO->translation()).norm(), 1e-3) << ta[i].instance;
  }
  const auto& sa = wa->scenario().shelf;
  const auto& sb = wb->scenario().shelf;
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) EXPECT_TRUE(sa[i].X_BO->isApprox(*sb[i].X_BO)) << sa[i].instance;
}

// A shelf with no gap K fits: no draw can pass, and the error names the file, the seed and why.
TEST(SceneDrawTest, AScenarioNoDrawCanMendIsRefusedNamingIt) {
  try {
    LoadReachableScenario(testing::DataFile("full_shelf.yaml"), 3, DefaultWorldPaths());
    FAIL() << "a scenario without a place was accepted";
  } catch (const RestockError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("full_shelf.yaml (seed 3)"), std::string::npos) << what;
    EXPECT_NE(what.find("'K'"), std::string::npos) << what;
    EXPECT_NE(what.find("board 1"), std::string::npos) << what;
  }
}

// `tray.reach_check: false` (the recognition scenes) keeps the seed's first draw unchecked.
TEST(SceneDrawTest, AnUncheckedScenarioKeepsItsFirstDraw) {
  const std::string path = ::testing::TempDir() + "/full_shelf_unchecked.yaml";
  {
    std::ifstream in(testing::DataFile("full_shelf.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("tray:\n"), 6, "tray:\n  reach_check: false\n");
    std::ofstream(path) << text;
  }
  const Scenario s = LoadReachableScenario(path, 3, DefaultWorldPaths());
  EXPECT_EQ(s.layout_draw, 0);
  EXPECT_TRUE(s.rejected_draws.empty());
  EXPECT_FALSE(CheckDrawReachable(*World::Build(s, DefaultWorldPaths())).ok());
}

}  // namespace
}  // namespace restock
