#include "sim/task/reach_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "sim/task/planning_scene.h"
#include "sim/task/scene_draw.h"
#include "core/planning/joint_path.h"
#include "core/planning/task_planner.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// K, the Ø 50 mm can: axisymmetric, so its reach does not depend on its yaw.
const ProductSpec& Can(const World& w) { return *w.scenario().catalogs.front().Find("K"); }

Vec3 MiddleOfBoard1(const World& w) {
  auto place = ShelfPlacePoint(w, 1, Can(w).FootprintRadius() + kPlaceSideClearance, std::nullopt, kPlaceDepth);
  if (!place.ok()) throw RestockError(place.error());
  return place.value();
}

// Spots whose product would overhang the rim are not tried; spots near the deck's middle row
// within 0.6 m of the base (the SIA5F's wrist centre reaches 0.63 m from its shoulder, the TCP
// 0.26 m beyond it) are taken and placed.
TEST(ReachMapTest, TheDeckIsMappedOnItsGridAndItsMiddleIsReached) {
  auto w = testing::BuildWorld(testing::DefaultScenePath());
  const FixtureLayout& L = w->layout();
  const double step = 0.15, r = Can(*w).FootprintRadius() + 0.02;
  const std::vector<DeckReach> map = DeckReachMap(*w, Can(*w), MiddleOfBoard1(*w), step, 1);
  const int nx = static_cast<int>(std::floor(L.tray_length_x / step + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor(L.tray_width_y / step + 1e-9)) + 1;
  ASSERT_EQ(map.size(), static_cast<size_t>(nx * ny));
  int tried = 0, near = 0;
  for (const DeckReach& c : map) {
    const bool on_deck = std::fabs(c.x - L.tray_centre.x()) <= L.tray_length_x / 2 - r &&
                         std::fabs(c.y - L.tray_centre.y()) <= L.tray_width_y / 2 - r;
    EXPECT_EQ(c.yaws_ok >= 0, on_deck) << c.x << ", " << c.y;
    tried += on_deck;
    if (on_deck && std::hypot(c.x, c.y) < 0.6 && std::fabs(c.y) < 0.25) {
      EXPECT_EQ(c.yaws_ok, 1) << c.x << ", " << c.y;
      ++near;
    }
  }
  EXPECT_GT(tried, near);
  EXPECT_GT(near, 0);
}

// 1.2 m from the base is twice the arm's reach: no grasp, and the reason names the grasp planner.
TEST(ReachMapTest, AProductBeyondReachIsRefusedWithTheReason) {
  auto w = testing::BuildWorld(testing::DefaultScenePath());
  auto collision = SceneCollisionWorld(*w);
  ASSERT_TRUE(collision.ok()) << collision.error().message;
  const Status far = CanTakeAndPlace(collision.value(), *w, Can(*w), PoseFromXyzYaw(Vec3(1.2, 0, -0.15), 0),
                                     MiddleOfBoard1(*w));
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().message.find("grasp"), std::string::npos) << far.error().message;
  const Status near = CanTakeAndPlace(collision.value(), *w, Can(*w), PoseFromXyzYaw(Vec3(0.42, 0, -0.15), 0),
                                      MiddleOfBoard1(*w));
  EXPECT_TRUE(near.ok()) << near.error().message;
}

// The middle of board 1 takes the can from the deck's middle; a row has one entry per place.
TEST(ReachMapTest, TheShelfRowHasOnePlacePerStep) {
  auto w = testing::BuildWorld(testing::DefaultScenePath());
  const double step = 0.25;
  const std::vector<double> ys = ShelfRowYs(*w, step);
  ASSERT_EQ(ys.size(), 4u);  // a 1 m shelf every 0.25 m, half a step in from each side
  EXPECT_NEAR(ys.front(), -w->layout().shelf_width / 2 + step / 2, 1e-12);
  const std::vector<bool> row = ShelfReachRow(*w, Can(*w), PoseFromXyzYaw(Vec3(0.42, 0, -0.15), 0), 1, step);
  ASSERT_EQ(row.size(), ys.size());
  EXPECT_TRUE(row[1]);  // y = -0.125: 0.6 m behind the base, within reach of the arm turned around
  EXPECT_TRUE(row[2]);
}

// The lowest clearance, along every straight move of the keyframes, between the fixtures and the
// arm short of its hand.
double LowestLinkClearance(const CollisionWorld& collision, const TaskKeyframes& k) {
  double lowest = INFINITY;
  for (const auto* move : {&k.approach, &k.lift, &k.release, &k.retreat})
    lowest = std::min(lowest, MinClearanceAlong(*move, [&](const VecX& q) {
      return collision.FixtureClearance(q, collision.chain().dof() - 1, 1.0).clearance_m;
    }, 0.01));
  return lowest;
}

// Bench task seed 13843: I's grasp pitched 50 deg put the wrist (link_r) 0.0 mm under board 2 in
// the release, and the arm pressed the board at 200 N. With the grasps pitched 50 deg as there,
// every straight move of the keyframes now keeps the arm short of its hand 5 mm from every
// fixture (5.6 mm); without the margin the same request plans a 1.0 mm graze.
TEST(ReachMapTest, StraightMovesKeepTheArmClearOfTheShelf) {
  const WorldPaths paths = DefaultWorldPaths();
  const Scenario s = LoadReachableScenario(testing::SourceDir() + "/scenes/bench_task.yaml", 13843, paths);
  auto w = World::Build(s, paths);
  const ProductSpec& spec = *w->scenario().catalogs.front().Find("I");
  std::vector<const ProductSpec*> specs;
  const ProductPlacement* target = nullptr;
  for (const auto& p : w->scenario().tray)
    if (Graspable(SpecOf(p, w->scenario().catalogs))) {
      specs.push_back(&SpecOf(p, w->scenario().catalogs));
      if (p.label == "I") target = &p;
    }
  ASSERT_NE(target, nullptr);
  const auto places = RowPlaces(*w, 1, specs);
  const size_t i = static_cast<size_t>(std::find(specs.begin(), specs.end(), &spec) - specs.begin());
  ASSERT_TRUE(places[i].ok()) << places[i].error().message;
  auto collision = SceneCollisionWorld(*w);
  ASSERT_TRUE(collision.ok()) << collision.error().message;
  TaskRequest request = ShelfTaskRequest(*w, collision.value().chain(), spec, *target->X_BO, places[i].value(), ArmJoints(*w));
  GraspPlannerConfig pitched;  // the run's grasp
  pitched.pitches_deg = {50};
  const auto kept = PlanTaskKeyframes(collision.value(), request, pitched);
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  std::cout << "[measured] with the margin: " << kept.value().grasp.rule << ", lowest clearance "
            << 1000 * LowestLinkClearance(collision.value(), kept.value()) << " mm\n";
  EXPECT_GE(LowestLinkClearance(collision.value(), kept.value()), request.link_fixture_margin_m - 1e-4);
  request.link_fixture_margin_m = 0;
  const auto grazing = PlanTaskKeyframes(collision.value(), request, pitched);
  ASSERT_TRUE(grazing.ok()) << grazing.error().message;
  std::cout << "[measured] without: " << grazing.value().grasp.rule << ", lowest clearance "
            << 1000 * LowestLinkClearance(collision.value(), grazing.value()) << " mm\n";
  EXPECT_LT(LowestLinkClearance(collision.value(), grazing.value()), 0.005);
}

}  // namespace
}  // namespace restock
