#include "sim/task/planning_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/planning/carry_timing.h"
#include "core/planning/path_validity.h"

#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/camera_octomap.h"
#include "core/planning/stomp.h"
#include "core/planning/task_planner.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/sensors/gl_context.h"
#include "sim/sensors/ground_truth.h"
#include "tests/build_paths.h"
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


// The scene's collision world agrees with the physics: the arm at its initial joints is clear of
// every fixture, and a TCP pushed 5 cm into the tray deck is a collision with the deck.
TEST(PlanningSceneTest, InitialPoseIsClearAndTheDeckIsSolid) {
  auto w = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  w->Reset();
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok()) << world.error().message;
  const VecX q0 = ArmJoints(*w);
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
  auto w = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  w->Reset();
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok());
  const SerialChain& chain = world.value().chain();
  const VecX q0 = ArmJoints(*w);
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
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  auto world = SceneCollisionWorld(backend.world());
  ASSERT_TRUE(world.ok());
  const VecX q0 = ArmJoints(backend.world());
  const auto truths = TrueProductPoses(backend.world());
  // The first tray product whose inside the TCP can reach pointing down.
  std::optional<IkSolution> inside;
  size_t product = 0;
  for (size_t i = 0; i < backend.world().scenario().tray.size() && !inside; ++i) {
    product = i;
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
  // With that product's box (grown 4 cm) left out of the map, as before a grasp, it is free.
  CameraOctomapConfig cut;
  const auto& placement = backend.world().scenario().tray[product];
  cut.left_out = {AroundProduct(SpecOf(placement, backend.world().scenario().catalogs), truths[product].X_BO, 0.04)};
  ASSERT_TRUE(UpdateOctomapFromCamera(world.value(), backend, "workspace", q0, cut).ok());
  EXPECT_FALSE(world.value().Check(inside->q).colliding) << world.value().Check(inside->q).other;
  EXPECT_FALSE(UpdateOctomapFromCamera(world.value(), backend, "ceiling", q0).ok());
}

// Stock marked `unmapped` is missing from the workspace camera's map, stock beside it is not: a
// probe box filling a product's volume (above the board, a fixture) meets the map at J, not at I,
// and at I again once the flag is cleared.
TEST(PlanningSceneTest, UnmappedStockIsLeftOutOfTheMap) {
  // The probe of `label`'s volume against the map built with or without the scenario's flag.
  auto probe = [](bool keep_flag, const std::string& label) {
    GlContext gl;
    const WorldPaths paths = DefaultWorldPaths();
    Scenario s = LoadScenario(testing::DataFile("unmapped_stock.yaml"), paths.assets_dir);
    if (!keep_flag)
      for (auto& p : s.shelf) p.unmapped = false;
    auto w = World::Build(s, paths);
    w->Settle(0.3);
    MujocoBackend backend(std::move(w), &gl);
    CollisionWorld world = MappedCollisionWorld(backend, {});
    const VecX q0 = ArmJoints(backend.world());
    const int tcp = world.chain().FrameIndex("tcp").value();
    const Pose X_BT = ForwardKinematics(world.chain(), q0, tcp);
    EXPECT_EQ(UnmappedStock(backend.world(), kLeftOutPadding).size(), keep_flag ? 1u : 0u);
    for (const ProductTruth& t : TrueProductPoses(backend.world())) {
      if (t.label != label || t.role != "shelf") continue;
      const ProductSpec& spec = *backend.world().scenario().catalogs.front().Find(label);
      CollisionShape box;
      box.type = CollisionShape::Type::kBox;
      box.size = spec.bounds.sizes() - Vec3(0.01, 0.01, 0.03);  // clear of the board it stands on
      box.X_FS = X_BT.inverse() * t.X_BO * Eigen::Translation3d(spec.bounds.center() + Vec3(0, 0, 0.01));
      world.Attach(box, tcp);
      return world.Check(q0);
    }
    ADD_FAILURE() << "no shelf product " << label;
    return CollisionReport{};
  };
  const CollisionReport mapped = probe(true, "J"), unmapped = probe(true, "I"), unflagged = probe(false, "I");
  EXPECT_TRUE(mapped.colliding);
  EXPECT_EQ(mapped.other, "octomap");
  EXPECT_FALSE(unmapped.colliding) << unmapped.robot_part << " / " << unmapped.other;
  EXPECT_TRUE(unflagged.colliding) << "the camera sees I when it is not marked unmapped";
  EXPECT_EQ(unflagged.other, "octomap");
}

// The five phases for a tray product of the default scene to the middle of board 1's widest gap
// (between J and H), in the world the workspace camera maps with the target cut out: each phase
// starts where the last ended, stays within limits and clear of everything on a dense re-check
// with the product attached while carried; the approach is a straight line of the TCP; the
// plan, timed at 50 Hz, keeps every joint within its speed limit.
// The first tray product of the default scene that plans to the middle of board 1's widest gap
// in the map the workspace camera gives with it cut out, each perceived `z_error_m` off its true
// height: its plan, the collision world and the request, or every product's failure.
struct TrayPlan {
  std::optional<TaskPlan> plan;
  std::optional<CollisionWorld> world;
  std::optional<TaskRequest> request;
  std::string failures;
};
TrayPlan PlanFirstTrayProduct(MujocoBackend& backend, double z_error_m = 0, const JointPlannerOptions& options = {}) {
  SeedOmpl(1);
  const World& w = backend.world();
  const auto truths = TrueProductPoses(w);
  const auto place = ShelfPlacePoint(w, 1, 0.1, std::nullopt);
  TrayPlan out;
  if (!place.ok()) {
    out.failures = place.error().message;
    return out;
  }
  for (size_t i = 0; i < w.scenario().tray.size() && !out.plan; ++i) {
    const ProductSpec& spec = SpecOf(w.scenario().tray[i], w.scenario().catalogs);
    out.world.emplace(SceneCollisionWorld(w).value());
    CameraOctomapConfig map;
    map.left_out = {AroundProduct(spec, truths[i].X_BO, 0.04)};
    if (auto s = UpdateOctomapFromCamera(*out.world, backend, "workspace", ArmJoints(w), map); !s.ok()) {
      out.failures = s.error().message;
      return out;
    }
    TaskRequest req;
    req.q_start = ArmJoints(w);
    req.product = spec;
    req.X_BO_product = Eigen::Translation3d(0, 0, z_error_m) * truths[i].X_BO;
    req.place_point_B = place.value();
    req.place_behind_front_m = w.layout().shelf_front_x - place.value().x();  // as ShelfTaskRequest
    // RRTConnect: in this scene STOMP does not find the carry of the one feasible product (F);
    // how often it does is the planning benchmark's business.
    auto r = PlanTask(*out.world, req, MakeJointPlanner("RRTConnect", *out.world, options).value());
    if (r.ok()) {
      out.plan = r.value();
      out.request = req;
    } else {
      out.failures += spec.label + ": " + r.error().message + "\n";
    }
  }
  return out;
}

TEST(PlanningSceneTest, FivePhasesFromTheTrayToTheShelf) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  TrayPlan tray = PlanFirstTrayProduct(backend);
  std::optional<TaskPlan>& plan = tray.plan;
  std::optional<CollisionWorld>& world = tray.world;
  std::optional<TaskRequest>& request = tray.request;
  const std::string& failures = tray.failures;
  ASSERT_TRUE(plan) << failures;
  const SerialChain& chain = world->chain();
  ASSERT_EQ(plan->phases.size(), 5u);
  const char* names[] = {"pre-grasp", "grasp", "manipulation", "release", "retreat"};
  const std::vector<double> clearances = PhaseClearances(*world, *plan, 0.005);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(plan->phases[k].name, names[k]);
    EXPECT_EQ(plan->phases[k].carrying, k == 2 || k == 3) << names[k];
    EXPECT_EQ(plan->phases[k].reaches_product, k == 1) << names[k];  // the grasp: the reactive layer stands aside
    EXPECT_EQ(plan->phases[k].sets_down, k == 3) << names[k];        // the release: guarded placing
    ASSERT_GE(plan->phases[k].waypoints.size(), 2u);
    if (k > 0) {
      EXPECT_LT((plan->phases[k].waypoints.front() - plan->phases[k - 1].waypoints.back()).norm(), 1e-12) << names[k];
    }
    for (const auto& q : plan->phases[k].waypoints) EXPECT_TRUE(chain.WithinLimits(q, 1e-9));
    EXPECT_GT(clearances[k], 0.0) << names[k] << " (" << failures << ")";
  }
  // The way to the pre-grasp keeps off the target (cut out of the map, but an obstacle until the
  // approach goes in around it).
  world->AddFixture(TargetObstacle(*request));
  EXPECT_GT(MinClearanceAlong(plan->phases[0].waypoints, [&](const VecX& q) { return world->Clearance(q).clearance_m; },
                              0.005),
            0.0);
  EXPECT_EQ(world->RemoveFixture(TargetObstacle(*request).name), 1);
  EXPECT_EQ(world->RemoveFixture(TargetObstacle(*request).name), 0);
  // The grasp approach: every waypoint's TCP on the line from the pre-grasp to the grasp (IK
  // tolerance 1e-5 m), the grasp frame reached.
  const auto& in = plan->phases[1].waypoints;
  const Vec3 a = ForwardKinematics(chain, in.front(), 0).translation(), b = ForwardKinematics(chain, in.back(), 0).translation();
  EXPECT_NEAR((b - a).norm(), 0.10, 1e-4);
  EXPECT_LT((b - plan->grasp.X_BG.translation()).norm(), 1e-4);
  for (const auto& q : in) {
    const Vec3 p = ForwardKinematics(chain, q, 0).translation();
    EXPECT_LT(((p - a) - (p - a).dot((b - a).normalized()) * (b - a).normalized()).norm(), 1e-4);
  }
  // The release starts out of the row (PreplaceStandoff back from the place, 2 cm higher), or,
  // where the arm cannot reach that far back (F, 17 cm deep, here), the plain stand-off; it goes
  // in level at that height and then straight down onto the board.
  const auto& release = plan->phases[3].waypoints;
  const Pose X_BT_end = ForwardKinematics(chain, release.back(), request->tcp_frame);
  const Pose X_BT_start = ForwardKinematics(chain, release.front(), request->tcp_frame);
  const double back = (X_BT_end.translation() - X_BT_start.translation()).head<2>().norm();
  Pose X_TO = plan->carried.X_FS;  // the product's frame, from its carried box's centre
  X_TO.translation() -= X_TO.linear() * request->product.bounds.center();
  const double out_of_row = PreplaceStandoff(*request, X_BT_end * X_TO);
  EXPECT_GT(out_of_row, request->place_approach_m);
  EXPECT_TRUE(std::fabs(back - out_of_row) < 1e-3 || std::fabs(back - request->place_approach_m) < 1e-3) << back;
  for (const auto& q : release) {
    const Vec3 p = ForwardKinematics(chain, q, request->tcp_frame).translation();
    if ((p - X_BT_end.translation()).head<2>().norm() > 1e-3) {
      EXPECT_NEAR(p.z(), X_BT_end.translation().z() + request->preplace_rise_m, 1e-4) << "moving in, the product went down";
    }
  }
  // Timed at 50 Hz: from the start to the retreat's end, no joint faster than its limit.
  const MotionLimits limits = ChainMotionLimits(chain, 0.5).value();
  const auto timed = TimeTaskPlan(*plan, limits);
  ASSERT_TRUE(timed.ok()) << timed.error().message;
  const SampledTrajectory& s = timed.value().samples;
  EXPECT_DOUBLE_EQ(s.period_s, 0.02);
  EXPECT_LT((s.q.front() - plan->phases.front().waypoints.front()).norm(), 1e-12);
  EXPECT_LT((s.q.back() - plan->phases.back().waypoints.back()).norm(), 1e-12);
  ASSERT_EQ(timed.value().phase_of_sample.size(), s.q.size());
  for (size_t k = 1; k < s.q.size(); ++k) {
    EXPECT_GE(timed.value().phase_of_sample[k], timed.value().phase_of_sample[k - 1]);
    for (int j = 0; j < chain.dof(); ++j)
      ASSERT_LE(std::abs(s.q[k][j] - s.q[k - 1][j]), limits.max_velocity[j] * s.period_s * 1.001) << "sample " << k;
  }
}

// A product perceived 4 mm lower than it stands (its box sunk into the deck) is still lifted: the
// straight lift passes its lower part only through where the product itself stood, so that part
// is not checked against the deck.
TEST(PlanningSceneTest, AProductPerceivedAFewMillimetresLowIsStillLifted) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  const TrayPlan low = PlanFirstTrayProduct(backend, -0.004);
  ASSERT_TRUE(low.plan) << low.failures;
  EXPECT_EQ(low.failures.find("lift"), std::string::npos) << low.failures;
}

// A hand left closed (a grasp lost stops the executor with the fingers shut) plans the next grasp
// as an open one: the plan starts by opening it, so the planner's fingers are open too. With the
// fingers as they stand, the closed fingers lie inside the product's hull on the approach.
TEST(PlanningSceneTest, AHandLeftClosedStillPlansTheNextGraspOpen) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  World& w = backend.mutable_world();
  for (int k = 0; k < 2; ++k) w.data()->qpos[w.ids().finger_qpos[k]] = w.model()->jnt_range[2 * w.ids().finger_joint[k]];
  mj_forward(w.model(), w.data());
  const TrayPlan closed = PlanFirstTrayProduct(backend);
  ASSERT_TRUE(closed.plan) << closed.failures;
  EXPECT_EQ(closed.failures.find("with grasped"), std::string::npos) << closed.failures;
}

// The most of `measure` over the carrying phases at 5 mrad steps, `load` attached with the carried box.
double MostAlongTheCarry(CollisionWorld& world, const TaskPlan& plan, double (*measure)(const CollisionWorld&, const VecX&),
                         std::optional<HeldLoad> load = std::nullopt) {
  world.Attach(plan.carried, plan.carried_frame, load);
  double most = 0;
  for (const TaskPhase& phase : plan.phases)
    for (size_t k = 0; phase.carrying && k + 1 < phase.waypoints.size(); ++k) {
      const VecX &a = phase.waypoints[k], &b = phase.waypoints[k + 1];
      const int steps = StepsBetween(a, b, 0.005);
      for (int s = 0; s <= steps; ++s) most = std::max(most, measure(world, a + (b - a) * (double(s) / steps)));
    }
  world.Detach();
  return most;
}
double MostCarriedTilt(CollisionWorld& world, const TaskPlan& plan) { return MostAlongTheCarry(world, plan, CarriedTilt); }

// What the carry's weight asks of the pads at most, and the bound the task's planner held it to:
// kCarriedHoldN, or what the carry's ends ask if more.
std::pair<double, double> MostHoldNeedAndBound(TrayPlan& p) {
  const HeldLoad load = HeldLoadOf(p.request->product, *p.plan).value();
  const std::vector<VecX>& carry = p.plan->phases.at(2).waypoints;
  p.world->Attach(p.plan->carried, p.plan->carried_frame, load);
  const double bound = std::max({kCarriedHoldN, CarriedHoldNeed(*p.world, carry.front()), CarriedHoldNeed(*p.world, carry.back())});
  return {MostAlongTheCarry(*p.world, *p.plan, CarriedHoldNeed, load), bound};
}

// The task's tilt bound reaches the carry: unbounded, the planner carries F (the first tray
// product it plans) leaning far over, the arm folding over its top to reach the shelf; bounded to
// 30 deg, it finds no carry of F within its budget, and the first product it plans (K) keeps
// within the bound all the way, the lift and the release included.
TEST(PlanningSceneTest, TheCarryKeepsTheProductWithinTheTiltAskedFor) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  TrayPlan free = PlanFirstTrayProduct(backend, 0, TaskPlannerOptions(1, JointPlannerOptions{}.budget, 180));
  ASSERT_TRUE(free.plan) << free.failures;
  EXPECT_GT(MostCarriedTilt(*free.world, *free.plan), 30 * M_PI / 180) << "unbounded, the test would mean nothing";
  TrayPlan bounded = PlanFirstTrayProduct(backend, 0, TaskPlannerOptions(1, JointPlannerOptions{}.budget, 30));
  ASSERT_TRUE(bounded.plan) << bounded.failures;
  EXPECT_NE(bounded.failures.find("F: "), std::string::npos) << bounded.failures;
  EXPECT_LE(MostCarriedTilt(*bounded.world, *bounded.plan), 30 * M_PI / 180 + 1e-9);
  EXPECT_THROW(TaskPlannerOptions(1, {}, 181), RestockError);
}

// The task's hold bound reaches the carry: F, the first tray product it plans, held 4 cm behind its
// centre of mass, is carried by the unbounded planner turned so far that its weight asks each pad
// for 34 N, past the 24 N bound; with the task's bound the carry asks no more than the bound (22 N;
// the lift and the placing move included, to 0.05 N: their IK keeps the grasp's orientation).
TEST(PlanningSceneTest, TheCarryKeepsTheWeightWhereThePadsHoldIt) {
  GlContext gl;
  MujocoBackend backend(testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3), &gl);
  JointPlannerOptions unbounded = TaskPlannerOptions(1, JointPlannerOptions{}.budget);
  unbounded.validity.carried_hold_n = std::numeric_limits<double>::infinity();
  TrayPlan free = PlanFirstTrayProduct(backend, 0, unbounded);
  ASSERT_TRUE(free.plan) << free.failures;
  ASSERT_EQ(free.request->product.label, "F");
  const auto [free_most, free_bound] = MostHoldNeedAndBound(free);
  EXPECT_GT(free_most, free_bound + 1) << "unbounded, the test would mean nothing";
  TrayPlan bounded = PlanFirstTrayProduct(backend, 0, TaskPlannerOptions(1, JointPlannerOptions{}.budget));
  ASSERT_TRUE(bounded.plan) << bounded.failures;
  ASSERT_EQ(bounded.request->product.label, "F");
  const auto [most, bound] = MostHoldNeedAndBound(bounded);
  EXPECT_LE(most, bound + 0.05);
  EXPECT_LT(bound, 40.0) << "the grasp itself must be holdable";
}

// A place the arm cannot reach is an error naming the phase, not a crash or a bad plan.
TEST(PlanningSceneTest, UnreachablePlaceIsAnErrorNamingThePhase) {
  auto w = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml", 0.3);
  auto world = SceneCollisionWorld(*w);
  ASSERT_TRUE(world.ok());
  const auto truths = TrueProductPoses(*w);
  // Products whose grasp is out of reach fail at an earlier phase; the first that reaches its
  // pre-place pose's IK is enough.
  std::string messages;
  for (size_t i = 0; i < w->scenario().tray.size() && messages.find("release (pre-place pose): IK") == std::string::npos;
       ++i) {
    TaskRequest req;
    req.q_start = ArmJoints(*w);
    req.product = SpecOf(w->scenario().tray[i], w->scenario().catalogs);
    req.X_BO_product = truths[i].X_BO;
    req.place_point_B = Vec3(-2.0, 0.0, -0.05);  // two metres behind the robot
    const auto r = PlanTask(world.value(), req, MakeJointPlanner("RRTConnect", world.value()).value());
    ASSERT_FALSE(r.ok());
    messages += r.error().message + "\n";
  }
  EXPECT_NE(messages.find("release (pre-place pose): IK"), std::string::npos) << messages;
}

// Board 1 of the default scene holds J (70 mm square at y = -0.2) and H (66 mm across at 0.2):
// three free stretches; the widest one's middle is the default place; a place on J is refused.
TEST(PlanningSceneTest, FreeShelfGapsBetweenStockedProducts) {
  auto w = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/default.yaml");
  const auto gaps = FreeShelfGaps(*w, 1);
  ASSERT_TRUE(gaps.ok());
  ASSERT_EQ(gaps.value().size(), 3u);
  EXPECT_NEAR(gaps.value()[0].y_min, -0.5, 1e-9);
  EXPECT_NEAR(gaps.value()[0].y_max, -0.235, 1e-3);
  EXPECT_NEAR(gaps.value()[1].y_min, -0.165, 1e-3);
  EXPECT_NEAR(gaps.value()[1].y_max, 0.167, 1e-3);
  EXPECT_NEAR(gaps.value()[2].y_min, 0.233, 1e-3);
  const auto middle = ShelfPlacePoint(*w, 1, 0.05, std::nullopt);
  ASSERT_TRUE(middle.ok());
  EXPECT_NEAR(middle.value().x(), -0.45 - 0.15, 1e-9);
  EXPECT_NEAR(middle.value().y(), 0.001, 1e-3);
  EXPECT_NEAR(middle.value().z(), -0.05, 1e-9);
  // Refilling a row: beside J's right side in the widest gap, then beside what was placed there.
  const auto beside = ShelfPlaceBesideStock(*w, 1, 0.05, 0.15);
  ASSERT_TRUE(beside.ok());
  EXPECT_NEAR(beside.value().y(), -0.165 + 0.05, 1e-3);
  const auto next = ShelfPlaceBesideStock(*w, 1, 0.05, 0.15, {{-0.165, beside.value().y() + 0.05}});
  ASSERT_TRUE(next.ok());
  EXPECT_NEAR(next.value().y(), beside.value().y() + 0.10, 1e-3);
  // A row filled to the end: each place exactly beside the last (rounding never refuses one), the
  // 0.332 m gap between J and H taking three products 2 x 0.0537 m wide, the fourth beside H.
  std::vector<ShelfGap> row;
  for (int k = 0; k < 4; ++k) {
    const auto p = ShelfPlaceBesideStock(*w, 1, 0.0537, 0.15, row);
    ASSERT_TRUE(p.ok()) << k << ": " << p.error().message;
    if (k < 3) {
      EXPECT_NEAR(p.value().y(), -0.165 + 0.0537 * (2 * k + 1), 1e-3) << k;
    }
    row.push_back({p.value().y() - 0.0537, p.value().y() + 0.0537});
  }
  EXPECT_NEAR(row.back().y_min, 0.233, 1e-3);  // no room left between J and H: beside H
  // Beside a product ending at -0.123398 m, r = 0.0584 m: (y_min + r) - r rounds below y_min.
  ASSERT_LT((-0.123398 + 0.0584) - 0.0584, -0.123398);
  EXPECT_TRUE(ShelfPlaceBesideStock(*w, 1, 0.0584, 0.15, {{-0.165, -0.123398}}).ok());
  const auto on_j = ShelfPlacePoint(*w, 1, 0.05, -0.2);
  ASSERT_FALSE(on_j.ok());
  EXPECT_NE(on_j.error().message.find("overlaps"), std::string::npos);
  EXPECT_FALSE(FreeShelfGaps(*w, 7).ok());
}

// Board 1 of the bench task scenes holds G (y = -0.40), J (-0.2) and H (0.2). E, F, I and K's row
// places, planned in that order, are disjoint and clear of the stock, so each stays free for its
// target while it waits. Packed as the targets came instead (E, I, K, then F after a failed
// recognition, bench task seeds 103 and 126), F's 0.217 m footprint found no room.
TEST(PlanningSceneTest, TheRowKeepsEachTargetsPlaceWhileItWaits) {
  auto w = testing::BuildWorld(restock::testing::SourceDir() + "/scenes/bench_task.yaml");
  const ProductCatalog& catalog = w->scenario().catalogs.front();
  const std::vector<const ProductSpec*> specs = {catalog.Find("E"), catalog.Find("F"), catalog.Find("I"), catalog.Find("K")};
  for (const ProductSpec* s : specs) ASSERT_NE(s, nullptr);
  const auto radius = [](const ProductSpec* s) { return s->FootprintRadius() + kPlaceSideClearance; };
  const auto places = RowPlaces(*w, 1, specs);
  ASSERT_EQ(places.size(), 4u);
  const auto stock = FreeShelfGaps(*w, 1);
  ASSERT_TRUE(stock.ok());
  for (size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(places[k].ok()) << k << ": " << places[k].error().message;
    const double y = places[k].value().y(), r = radius(specs[k]);
    EXPECT_NEAR(places[k].value().z(), w->layout().shelf_board_z[1], 1e-9);
    EXPECT_TRUE(std::any_of(stock.value().begin(), stock.value().end(), [&](const ShelfGap& g) {
      return y - r >= g.y_min - 1e-6 && y + r <= g.y_max + 1e-6;
    })) << k << " at y " << y << " overlaps the stock";
    for (size_t j = 0; j < k; ++j)
      EXPECT_GE(std::fabs(y - places[j].value().y()), r + radius(specs[j]) - 1e-6) << k << " overlaps " << j;
  }
  std::vector<ShelfGap> packed;
  for (size_t k : {0, 2, 3}) {
    const auto p = ShelfPlaceBesideStock(*w, 1, radius(specs[k]), kPlaceDepth, packed);
    ASSERT_TRUE(p.ok()) << k;
    packed.push_back({p.value().y() - radius(specs[k]), p.value().y() + radius(specs[k])});
  }
  EXPECT_FALSE(ShelfPlaceBesideStock(*w, 1, radius(specs[1]), kPlaceDepth, packed).ok());
}

}  // namespace
}  // namespace restock
