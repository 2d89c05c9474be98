#include "sim/judge/contact_monitor.h"

#include <gtest/gtest.h>

#include "tests/sim/test_worlds.h"
#include "sim/scenario/repository_root.h"

namespace restock {
namespace {

// The default scene at rest, nothing touched by the robot: a tray product "held" (as if carried)
// presses the tray deck with its weight, which counts only when the deck is not its support; a
// product that is neither robot nor held counts for nothing.
TEST(ContactMonitorTest, AHeldProductPressesOnlyWhatIsNotItsSupport) {
  auto w = testing::BuildWorld(RepositoryRoot() + "/scenes/default.yaml", 0.5);
  int body = -1;
  double mass = 0;
  for (const auto& p : w->ids().products)
    if (p.instance == "F") {
      body = p.body;
      mass = w->model()->body_mass[p.body];
    }
  ASSERT_GE(body, 0);
  PressRules rules;
  EXPECT_EQ(LargestPress(*w, -1, rules).force_n, 0.0);  // the arm touches nothing
  const Press on_deck = LargestPress(*w, body, rules);
  // F stands on the deck on a few contact points: the largest carries a share of its weight
  // (at least a tenth), at most all of it.
  EXPECT_GT(on_deck.force_n, 0.1 * mass * 9.81);
  EXPECT_LT(on_deck.force_n, mass * 9.81 * 1.05);
  EXPECT_NE(on_deck.pair.find("tray_deck"), std::string::npos) << on_deck.pair;
  rules.held_supports = {"tray_deck"};
  EXPECT_EQ(LargestPress(*w, body, rules).force_n, 0.0);
}

}  // namespace
}  // namespace restock
