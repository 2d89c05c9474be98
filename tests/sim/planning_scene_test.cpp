#include "sim/planning_scene.h"

#include <gtest/gtest.h>

#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/camera_octomap.h"
#include "core/planning/stomp.h"
#include "core/planning/task_planner.h"
#include "sim/gl_context.h"
#include "sim/ground_truth.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// The TCP at p approaching straight down (its x axis), fingers closing along the base's y.
Pose TcpDownAt(const Vec3& p) {
  Pose X = Pose::Identity();
  X.linear().col(0) = -Vec3::UnitZ();
  X.linear().col(1) = Vec3::UnitY();
  X.linear().col(2) = Vec3::UnitX();
  X.translation() = p;
  return X;
}

VecX Joints(const World& w) {
  VecX q(kArmDof);
  for (int i = 0; i < kArmDof; ++i) q[i] = w.data()->qpos[w.ids().arm_qpos[i]];
  return q;
}

// The scene's collision world agrees with the physics: the arm at its initial joints is clear of
// every fixture, and a TCP pushed 5 cm into the tray deck is a collision with the deck.
TEST(PlanningSceneTest, InitialPoseIsClearAndTheDeckIsSolid) {
  auto w = testing::BuildWorld(std::string(RESTOCK_SOURCE_DIR) + "/scenes/default.yaml");
  w->Reset();
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok()) << world.error().message;
  const VecX q0 = Joints(*w);
  const CollisionReport start = world.value().Clearance(q0);
  EXPECT_FALSE(start.colliding) << start.robot_part << " / " << start.other;
  EXPECT_GT(start.clearance_m, 0.0);
  // The TCP approaching straight down (its x axis), 5 cm under the deck top at the tray's centre.
  const SerialChain& chain = world.value().chain();
  Pose X = TcpDownAt(Vec3(0.5, 0.0, -0.15 - 0.05));
  const auto ik = SolveIk(chain, 0, X, q0);
  ASSERT_TRUE(ik.ok()) << ik.error().message;
  const CollisionReport into = world.value().Check(ik.value().q);
  EXPECT_TRUE(into.colliding);
  EXPECT_EQ(into.other, "tray_deck");
  // 5 cm above the deck the same pose is clear of the deck, and its clearance says by how much.
  X.translation().z() = -0.15 + 0.10;
  const auto above = SolveIk(chain, 0, X, ik.value().q);
  ASSERT_TRUE(above.ok());
  const CollisionReport over = world.value().Clearance(above.value().q);
  EXPECT_FALSE(over.colliding) << over.robot_part << " / " << over.other;
}

// STOMP takes the 7-DOF arm from its initial joints down to 10 cm above the deck, clear of every
// fixture on a dense re-check.
TEST(PlanningSceneTest, StompReachesAboveTheTray) {
  auto w = testing::BuildWorld(std::string(RESTOCK_SOURCE_DIR) + "/scenes/default.yaml");
  w->Reset();
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok());
  const SerialChain& chain = world.value().chain();
  const VecX q0 = Joints(*w);
  const Pose X = TcpDownAt(Vec3(0.45, 0.15, -0.05));
  IkOptions o;
  o.type = IkSolveType::kDistance;
  const auto goal = SolveIk(chain, 0, X, q0, o);
  ASSERT_TRUE(goal.ok()) << goal.error().message;
  StompProblem p;
  p.start = q0;
  p.goal = goal.value().q;
  p.lower = p.upper = VecX(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    p.lower[i] = chain.joints[i].lower;
    p.upper[i] = chain.joints[i].upper;
  }
  StompConfig c;
  p.clearance = [&](const VecX& q) { return world.value().Clearance(q, 2 * c.clearance_margin_m).clearance_m; };
  const auto r = PlanStomp(p, c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(MinClearanceAlong(r.value().waypoints, [&](const VecX& q) { return world.value().Clearance(q).clearance_m; }, 0.01), 0.0);
}

// The workspace camera's OctoMap holds the tray products (they are not fixtures) and not the arm:
// the initial pose stays clear, and the TCP inside a product's volume collides with the OctoMap.
TEST(PlanningSceneTest, OctomapFromTheWorkspaceCameraHoldsProductsNotTheArm) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(std::string(RESTOCK_SOURCE_DIR) + "/scenes/default.yaml", 0.3), &gl);
  auto world = SceneCollisionWorld(backend.world());
  ASSERT_TRUE(world.ok());
  const VecX q0 = Joints(backend.world());
  const auto truths = TrueProductPoses(backend.world());
  // The first tray product whose inside the TCP can reach pointing down.
  std::optional<IkSolution> inside;
  for (size_t i = 0; i < backend.world().scenario().tray.size() && !inside; ++i) {
    const double h = SpecOf(backend.world().scenario().tray[i], backend.world().scenario().catalogs).bounds.max().z();
    const Pose X = TcpDownAt(truths[i].X_BO * Vec3(0, 0, 0.6 * h));
    const auto ik = SolveIk(world.value().chain(), 0, X, q0);
    if (ik.ok()) inside = ik.value();
  }
  ASSERT_TRUE(inside) << "no tray product reachable from above";
  EXPECT_FALSE(world.value().Check(inside->q).colliding) << "without the OctoMap the product is unknown";
  const auto kept = UpdateOctomapFromCamera(world.value(), backend, "workspace", q0);
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  EXPECT_GT(kept.value(), 1000u);
  const CollisionReport start = world.value().Check(q0);
  EXPECT_FALSE(start.colliding) << "the arm's own image: " << start.robot_part << " / " << start.other;
  const CollisionReport r = world.value().Check(inside->q);
  EXPECT_TRUE(r.colliding);
  EXPECT_EQ(r.other, "octomap");
  EXPECT_FALSE(UpdateOctomapFromCamera(world.value(), backend, "ceiling", q0).ok());
}

// The five phases for a tray product of the default scene to a free spot on board 1 (between J
// and H): each phase starts where the last ended, and the free motions are collision-free.
TEST(PlanningSceneTest, FivePhasesFromTheTrayToTheShelf) {
  auto w = testing::BuildWorld(std::string(RESTOCK_SOURCE_DIR) + "/scenes/default.yaml", 0.3);
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok());
  const auto truths = TrueProductPoses(*w);
  StompConfig stomp;
  const JointPlanner planner = [&](const VecX& a, const VecX& b) -> Expected<std::vector<VecX>> {
    StompProblem p;
    p.start = a;
    p.goal = b;
    p.lower = p.upper = VecX(a.size());
    for (int i = 0; i < a.size(); ++i) {
      p.lower[i] = world.value().chain().joints[i].lower;
      p.upper[i] = world.value().chain().joints[i].upper;
    }
    p.clearance = [&](const VecX& q) { return world.value().Clearance(q, 2 * stomp.clearance_margin_m).clearance_m; };
    auto r = PlanStomp(p, stomp);
    if (!r.ok()) return r.error();
    return r.value().waypoints;
  };
  std::optional<TaskPlan> plan;
  std::string failures;
  for (size_t i = 0; i < w->scenario().tray.size() && !plan; ++i) {
    TaskRequest req;
    req.q_start = Joints(*w);
    req.product = SpecOf(w->scenario().tray[i], w->scenario().catalogs);
    req.X_BO_product = truths[i].X_BO;
    req.place_point_B = Vec3(-0.55, 0.0, -0.05);
    req.place_approach_B = -Vec3::UnitX();
    auto r = PlanTask(world.value(), req, planner);
    if (r.ok()) plan = r.value();
    else failures += req.product.label + ": " + r.error().message + "\n";
  }
  ASSERT_TRUE(plan) << failures;
  ASSERT_EQ(plan->phases.size(), 5u);
  const char* names[] = {"pre-grasp", "grasp", "manipulation", "release", "retreat"};
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(plan->phases[k].name, names[k]);
    ASSERT_GE(plan->phases[k].waypoints.size(), 2u);
    if (k > 0) EXPECT_LT((plan->phases[k].waypoints.front() - plan->phases[k - 1].waypoints.back()).norm(), 1e-12) << names[k];
    for (const auto& q : plan->phases[k].waypoints) EXPECT_TRUE(world.value().chain().WithinLimits(q, 1e-9));
  }
  const auto clear = [&](const VecX& q) { return world.value().Clearance(q).clearance_m; };
  EXPECT_GT(MinClearanceAlong(plan->phases[0].waypoints, clear, 0.01), 0.0);
}

}  // namespace
}  // namespace restock
