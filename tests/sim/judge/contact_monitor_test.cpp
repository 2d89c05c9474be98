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

// C moved into F: with F held, C is touched by F's geom; with nothing held, by nothing (two tray
// products touching is not the robot's doing); at rest the robot touches nothing.
TEST(ContactMonitorTest, ATouchOfTheHeldProductNamesWhatItTouched) {
  auto w = testing::BuildWorld(RepositoryRoot() + "/scenes/default.yaml", 0.5);
  EXPECT_TRUE(RobotTouches(*w, -1).empty());
  int f = -1, c = -1;
  for (const auto& p : w->ids().products) {
    if (p.instance == "F") f = p.body;
    if (p.instance == "C") c = p.body;
  }
  ASSERT_GE(f, 0);
  ASSERT_GE(c, 0);
  const mjModel* m = w->model();
  mjData* d = w->data();
  const int qc = m->jnt_qposadr[m->body_jntadr[c]], qf = m->jnt_qposadr[m->body_jntadr[f]];
  for (int k = 0; k < 3; ++k) d->qpos[qc + k] = d->qpos[qf + k] + (k == 2 ? 0.05 : 0.0);
  mj_forward(m, d);
  EXPECT_TRUE(RobotTouches(*w, -1).empty());
  const std::vector<Touch> touches = RobotTouches(*w, f);
  ASSERT_FALSE(touches.empty());
  for (const Touch& t : touches) {
    EXPECT_EQ(t.product_body, c);
    EXPECT_NE(t.by.find("F"), std::string::npos) << t.by;
  }
}

}  // namespace
}  // namespace restock
