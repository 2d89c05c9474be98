#include "sim/world/product_sleep.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/kinematics/inverse_kinematics.h"
#include "sim/task/planning_scene.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {


// Steps the physics `seconds` with the arm held by gravity compensation, `sleep` deciding first.
void StepFor(World& w, ProductSleep* sleep, double seconds) {
  const mjModel* m = w.model();
  mjData* d = w.data();
  for (int s = 0; s < static_cast<int>(std::lround(seconds / m->opt.timestep)); ++s) {
    for (int dof : w.ids().arm_dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    if (sleep) sleep->BeforeStep();
    mj_step(m, d);
  }
}

Vec3 Position(const World& w, int body) { return Vec3(w.data()->xpos + 3 * body); }

TEST(ProductSleepTest, ProductsAtRestSleepWhereTheyRestAndDropTheirContacts) {
  auto asleep_world = testing::BuildWorld(testing::DefaultScenePath(), 1.0);
  auto awake_world = testing::BuildWorld(testing::DefaultScenePath(), 1.0);
  ProductSleep sleep(*asleep_world);
  const SleepConfig config;
  StepFor(*asleep_world, &sleep, config.still_time_s + 0.1);
  StepFor(*awake_world, nullptr, config.still_time_s + 0.1);
  const int n = sleep.asleep();
  const int products = static_cast<int>(asleep_world->ids().products.size());
  std::cout << "[measured] " << n << " of " << products << " products asleep; contacts " << asleep_world->data()->ncon
            << " asleep, " << awake_world->data()->ncon << " awake\n";
  // The shelf stock is far from the arm at its ready pose: all of it sleeps.
  EXPECT_GE(n, static_cast<int>(asleep_world->scenario().shelf.size()));
  // Each sleeper stood on at least one contact, now gone.
  EXPECT_LE(asleep_world->data()->ncon, awake_world->data()->ncon - n);
  // Sleepers are held exactly; a second later they have not moved at all.
  std::vector<Vec3> before;
  for (const auto& p : asleep_world->ids().products) before.push_back(Position(*asleep_world, p.body));
  StepFor(*asleep_world, &sleep, 1.0);
  EXPECT_EQ(sleep.asleep(), n);
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_LT((Position(*asleep_world, asleep_world->ids().products[i].body) - before[i]).norm(), 1e-9);
}

TEST(ProductSleepTest, AHandOrAPullWakesAProductAndItSettlesBackWhereItSlept) {
  auto w = testing::BuildWorld(testing::DefaultScenePath(), 1.0);
  ProductSleep sleep(*w);
  const SleepConfig config;
  StepFor(*w, &sleep, config.still_time_s + 0.1);
  const int stock = w->ids().products.back().body;  // shelf stock, far from the arm
  ASSERT_TRUE(sleep.IsAsleep(stock));
  const Vec3 rest = Position(*w, stock);
  sleep.Wake(stock);
  EXPECT_FALSE(sleep.IsAsleep(stock));
  // Awake and nothing touches it: it stays where it slept, within how far a product slower than
  // the still speed creeps over the still time.
  StepFor(*w, &sleep, 0.05);
  EXPECT_LT((Position(*w, stock) - rest).norm(), config.still_speed_m_s * config.still_time_s);
  StepFor(*w, &sleep, config.still_time_s + 0.1);
  ASSERT_TRUE(sleep.IsAsleep(stock)) << "asleep again";
  // A hand lifts it 1 cm: the next step wakes it, and it falls back onto its board.
  w->data()->qpos[w->model()->jnt_qposadr[w->model()->body_jntadr[stock]] + 2] += 0.01;
  StepFor(*w, &sleep, 0.001);
  EXPECT_FALSE(sleep.IsAsleep(stock));
  StepFor(*w, &sleep, 0.5);
  EXPECT_LT(std::fabs(Position(*w, stock).z() - rest.z()), config.still_speed_m_s * config.still_time_s);
}

TEST(ProductSleepTest, TheRobotNearAProductWakesItBeforeItCanTouchIt) {
  auto w = testing::BuildWorld(testing::DefaultScenePath(), 1.0);
  ProductSleep sleep(*w);
  StepFor(*w, &sleep, 0.5);
  // Every tray product sleeps with the arm at its ready pose; put the TCP 3 cm above the first
  // of them the arm reaches with its ready orientation.
  for (size_t i = 0; i < w->scenario().tray.size(); ++i)
    ASSERT_TRUE(sleep.IsAsleep(w->ids().products[i].body)) << w->scenario().tray[i].instance;
  const SerialChain chain = ArmChain(*w).value();
  int target = -1;
  Expected<IkSolution> ik = MakeError(ErrorCode::kNotFound, "the ready orientation reaches no tray product");
  for (size_t i = 0; i < w->scenario().tray.size() && target < 0; ++i) {
    const int body = w->ids().products[i].body;
    Pose X = ForwardKinematics(chain, ArmJoints(*w), 0);
    const ProductSpec& spec = SpecOf(w->scenario().tray[i], w->scenario().catalogs);
    X.translation() = Position(*w, body) + Vec3(0, 0, spec.bounds.max().z() + 0.03);
    ik = SolveIk(chain, 0, X, ArmJoints(*w));
    if (ik.ok()) target = body;
  }
  ASSERT_TRUE(ik.ok()) << ik.error().message;
  ShowArmAt(*w, ik.value().q);
  sleep.BeforeStep();
  EXPECT_FALSE(sleep.IsAsleep(target));
}

// scenes/default.yaml with its physics block given `line` as well.
std::string DefaultSceneWithPhysics(const std::string& name, const std::string& line) {
  std::ifstream in(testing::DefaultScenePath());
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string block = "physics:\n  timestep_s: 0.001\n";
  text.replace(text.find(block), block.size(), block + "  " + line + "\n");
  const std::string path = ::testing::TempDir() + "/default_physics_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(ProductSleepTest, TheScenarioTurnsItOff) {
  MujocoBackend off(testing::BuildWorld(DefaultSceneWithPhysics("off", "sleep_products: false"), 1.0), nullptr);
  MujocoBackend on(testing::BuildWorld(testing::DefaultScenePath(), 1.0), nullptr);
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(off.WaitForNextCycle().ok());
    ASSERT_TRUE(on.WaitForNextCycle().ok());
  }
  EXPECT_EQ(off.SleepingProducts(), 0);
  EXPECT_GT(on.SleepingProducts(), 0);
  const std::string bad = testing::ScenarioError(DefaultSceneWithPhysics("bad", "sleep_products: 3"));
  EXPECT_NE(bad.find("physics.sleep_products"), std::string::npos) << bad;
}

}  // namespace
}  // namespace restock
