#include "sim/scenario/domain_randomization.h"

#include <gtest/gtest.h>


#include "sim/scenario/repository_root.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/world/world.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

using testing::DefaultSceneWith;
using testing::ScenarioError;

constexpr const char* kRanges = R"(randomization:
  mass_scale: [0.8, 1.25]
  friction_scale: [0.7, 1.3]
  com_offset_m: 0.01
  pad_friction: [0.6, 1.0]
  depth_noise_scale: [1.0, 2.0]
  camera_translation_m: 0.005
  camera_rotation_deg: 0.5
  lighting: [0.5, 1.5]
  initial_joint_offset_deg: 5
  stock_offset_m: 0.02
)";

std::unique_ptr<World> Build(const std::string& file, std::optional<uint64_t> seed = std::nullopt) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario s = LoadScenario(file, paths.assets_dir);
  if (seed) OverrideSeed(s, *seed);
  return World::Build(std::move(s), paths);
}

int Body(const World& w, const std::string& instance) {
  for (const auto& p : w.ids().products)
    if (p.instance == instance) return p.body;
  return -1;
}

// Every drawn value lies in its range and is what the world simulates, while the robot's view (the
// catalog) is left as it was.
TEST(DomainRandomizationTest, TheDrawIsInItsRangesAndIsWhatTheWorldSimulates) {
  const std::string file = DefaultSceneWith("ranges", kRanges);
  auto plain = Build(RepositoryRoot() + "/scenes/default.yaml");
  auto w = Build(file);
  const RandomizationDraw& d = w->scenario().drawn;
  ASSERT_TRUE(d.applied);
  const mjModel* m = w->model();
  ASSERT_EQ(d.products.size(), w->ids().products.size());
  for (const auto& p : d.products) {
    EXPECT_GE(p.mass_scale, 0.8);
    EXPECT_LE(p.mass_scale, 1.25);
    EXPECT_GE(p.friction_scale, 0.7);
    EXPECT_LE(p.friction_scale, 1.3);
    EXPECT_LE(p.com_offset_m.cwiseAbs().maxCoeff(), 0.01);
    const int b = Body(*w, p.instance), b0 = Body(*plain, p.instance);
    EXPECT_NEAR(m->body_mass[b], p.mass_scale * plain->model()->body_mass[b0], 1e-9) << p.instance;
    EXPECT_NEAR(m->body_ipos[3 * b] - plain->model()->body_ipos[3 * b0], p.com_offset_m.x(), 1e-9) << p.instance;
  }
  // The catalog the robot plans with still has the nominal masses.
  EXPECT_EQ(w->scenario().catalogs.front().Find("F")->mass_kg, plain->scenario().catalogs.front().Find("F")->mass_kg);
  // Pads: their friction is the contact's.
  EXPECT_GE(d.pad_friction, 0.6);
  EXPECT_LE(d.pad_friction, 1.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(m->geom_friction[3 * w->ids().pad_geom[k]], d.pad_friction);
    EXPECT_GT(m->geom_priority[w->ids().pad_geom[k]], 0);
  }
  // Depth noise and lighting.
  EXPECT_NEAR(w->scenario().cameras[0].noise.subpixel_px, d.depth_noise_scale * plain->scenario().cameras[0].noise.subpixel_px, 1e-12);
  EXPECT_GE(d.lighting, 0.5);
  EXPECT_LE(d.lighting, 1.5);
  // The tray camera's nominal mount moved by the draw; the true camera did not.
  MujocoBackend a(std::move(w), nullptr), b(std::move(plain), nullptr);
  const Pose X_nominal = a.Info().cameras[0].X_BC_nominal, X_nominal0 = b.Info().cameras[0].X_BC_nominal;
  EXPECT_GT((X_nominal.translation() - X_nominal0.translation()).norm(), 0);
  EXPECT_LE((X_nominal.translation() - X_nominal0.translation()).norm(), std::sqrt(3.0) * 0.005 + 0.01 * std::sqrt(3.0));
  // The arm's start and the stock.
  ASSERT_EQ(d.initial_joint_offset_deg.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(d.initial_joint_offset_deg[i]), 5);
    EXPECT_NEAR(a.ReadJointState().value().position_rad[i] - b.ReadJointState().value().position_rad[i],
                d.initial_joint_offset_deg[i] * M_PI / 180, 1e-9);
  }
  ASSERT_EQ(d.stock_offset_m.size(), a.world().scenario().shelf.size());
  for (size_t i = 0; i < d.stock_offset_m.size(); ++i)
    EXPECT_NEAR(a.world().scenario().shelf[i].X_BO->translation().y() - b.world().scenario().shelf[i].X_BO->translation().y(),
                d.stock_offset_m[i], 1e-12);
}

TEST(DomainRandomizationTest, TheSameSeedDrawsTheSameAndAnotherSeedOtherwise) {
  const std::string file = DefaultSceneWith("seeds", kRanges);
  auto a = Build(file, 3), b = Build(file, 3), c = Build(file, 4);
  const RandomizationDraw &x = a->scenario().drawn, &y = b->scenario().drawn, &z = c->scenario().drawn;
  EXPECT_EQ(x.pad_friction, y.pad_friction);
  EXPECT_EQ(x.lighting, y.lighting);
  EXPECT_EQ(x.initial_joint_offset_deg, y.initial_joint_offset_deg);
  EXPECT_EQ(x.products.front().mass_scale, y.products.front().mass_scale);
  EXPECT_NE(x.pad_friction, z.pad_friction);
  EXPECT_NE(x.initial_joint_offset_deg, z.initial_joint_offset_deg);
}

// A redraw of the scene (the reach check's, sim/task/scene_draw.h) draws the randomisation again,
// so a stock draw that leaves the row no room is not kept for every tray draw; draw 0 stays the
// seed's own, and each draw repeats.
TEST(DomainRandomizationTest, ARedrawDrawsTheRandomisationAgain) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario s = LoadScenario(DefaultSceneWith("redraw", kRanges), paths.assets_dir);
  OverrideSeed(s, 3);
  Scenario redrawn = s;
  redrawn.layout_draw = 1;
  const auto first = World::Build(s, paths), again = World::Build(s, paths);
  const auto second = World::Build(redrawn, paths), second_again = World::Build(redrawn, paths);
  EXPECT_EQ(DrawSeed(s), 3u);
  EXPECT_NE(DrawSeed(redrawn), 3u);
  const RandomizationDraw &a = first->scenario().drawn, &b = second->scenario().drawn;
  ASSERT_FALSE(a.stock_offset_m.empty());
  EXPECT_NE(a.stock_offset_m, b.stock_offset_m);
  EXPECT_NE(a.pad_friction, b.pad_friction);
  EXPECT_NE(a.initial_joint_offset_deg, b.initial_joint_offset_deg);
  EXPECT_EQ(b.stock_offset_m, second_again->scenario().drawn.stock_offset_m);
  EXPECT_EQ(a.pad_friction, again->scenario().drawn.pad_friction);
}

TEST(DomainRandomizationTest, WithoutTheBlockNothingIsDrawn) {
  auto w = Build(RepositoryRoot() + "/scenes/default.yaml");
  EXPECT_FALSE(w->scenario().drawn.applied);
  EXPECT_EQ(w->model()->geom_priority[w->ids().pad_geom[0]], 0);
}

TEST(DomainRandomizationTest, BadRangesAreNamed) {
  auto message = [](const std::string& name, const std::string& yaml) { return ScenarioError(DefaultSceneWith(name, yaml)); };
  EXPECT_NE(message("inverted", "randomization: {mass_scale: [1.2, 0.8]}\n").find("randomization.mass_scale"), std::string::npos);
  EXPECT_NE(message("unknown", "randomization: {gravity: [1, 2]}\n").find("gravity"), std::string::npos);
  EXPECT_NE(message("pads", "randomization: {pad_friction: [0, 1]}\n").find("pad_friction"), std::string::npos);
  EXPECT_NE(message("far", "randomization: {camera_rotation_deg: 30}\n").find("camera_rotation_deg"), std::string::npos);
}

}  // namespace
}  // namespace restock
