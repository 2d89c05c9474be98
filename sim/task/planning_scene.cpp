#include "sim/task/planning_scene.h"

#include "sim/sensors/ground_truth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <iostream>

#include "core/catalog/product_symmetry.h"
#include "core/kinematics/inverse_kinematics.h"
#include "core/planning/carry_timing.h"
#include "core/planning/grasp_planner.h"
#include "core/planning/joint_planners.h"
#include "sim/world/chain_from_mjcf.h"

namespace restock {

Expected<SerialChain> ArmChain(const World& world) {
  return ChainFromModel(world.model(), world.robot().base_body, world.robot().ChainFrames());
}

Expected<std::vector<CollisionShape>> StaticFixtures(const World& world) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  std::vector<CollisionShape> out;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_bodyid[i] != 0 || !IsCollisionGeom(m, i)) continue;
    if (m->geom_type[i] == mjGEOM_PLANE) {
      // A slab under the plane, as wide as its extent (or 8 m).
      const mjtNum* size = m->geom_size + 3 * i;
      const char* gname = mj_id2name(m, mjOBJ_GEOM, i);
      CollisionShape s;
      s.name = gname ? gname : "plane" + std::to_string(i);
      s.type = CollisionShape::Type::kBox;
      s.size = Vec3(size[0] > 0 ? 2 * size[0] : 8.0, size[1] > 0 ? 2 * size[1] : 8.0, 0.1);
      s.X_FS.translation() = Vec3(d->geom_xpos + 3 * i);
      s.X_FS.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * i);
      s.X_FS.translation() -= s.X_FS.linear().col(2) * 0.05;
      out.push_back(s);
      continue;
    }
    auto shape = GeomShape(m, d, i);
    if (!shape.ok()) return MakeError(shape.error().code, "static fixtures: " + shape.error().message);
    out.push_back(shape.value());
  }
  return out;
}

Expected<RobotGeometry> ArmGeometry(const World& world, const SerialChain& chain) {
  // The hand as every plan begins, open (the executor opens it first), whatever it holds now:
  // after a grasp lost the fingers stand closed, and a closed hand's fingers lie inside the
  // product's hull on the straight approach (I and K no_grasp after a drop, tuning seeds 101, 114).
  const mjModel* m = world.model();
  std::unique_ptr<mjData, void (*)(mjData*)> open(mj_copyData(nullptr, m, world.data()), mj_deleteData);
  if (!open) return MakeError(ErrorCode::kInternal, "arm geometry: cannot copy the simulation state");
  for (int k = 0; k < 2; ++k)
    open->qpos[world.ids().finger_qpos[k]] = m->jnt_range[2 * world.ids().finger_joint[k] + 1];
  mj_kinematics(m, open.get());
  auto geometry = RobotGeometryFromModel(m, open.get(), chain, ArmJoints(world));
  if (geometry.ok()) geometry.value().self_exclusion = world.robot().self_collision_exclusion;
  return geometry;
}

Expected<CollisionWorld> SceneCollisionWorld(const World& world) {
  auto chain = ArmChain(world);
  if (!chain.ok()) return chain.error();
  auto geometry = ArmGeometry(world, chain.value());
  if (!geometry.ok()) return geometry.error();
  auto fixtures = StaticFixtures(world);
  if (!fixtures.ok()) return fixtures.error();
  CollisionWorld w(chain.value(), geometry.value());
  for (const auto& f : fixtures.value()) w.AddFixture(f);
  return w;
}

void AddTrueProductBoxes(CollisionWorld& collision, const World& world,
                         const std::function<bool(const ProductTruth&)>& include, double padding_m) {
  for (const ProductTruth& t : TrueProductPoses(world)) {
    if (!include(t)) continue;
    const ProductSpec* spec = nullptr;
    for (const auto& c : world.scenario().catalogs)
      if (c.set_id == t.set_id) spec = c.Find(t.label);
    if (!spec) continue;
    CollisionShape box;
    box.type = CollisionShape::Type::kBox;
    box.size = spec->bounds.sizes() + Vec3::Constant(2 * padding_m);
    box.X_FS = t.X_BO * Eigen::Translation3d(spec->bounds.center());
    box.name = t.instance;
    collision.AddFixture(box);
  }
}

std::vector<LeftOutBox> UnmappedStock(const World& world, double padding_m) {
  std::vector<LeftOutBox> boxes;
  const auto truths = TrueProductPoses(world);
  for (const ProductPlacement& p : world.scenario().shelf) {
    if (!p.unmapped) continue;
    for (const ProductTruth& t : truths)
      if (t.instance == p.instance) boxes.push_back(AroundProduct(SpecOf(p, world.scenario().catalogs), t.X_BO, padding_m));
  }
  return boxes;
}

CollisionWorld MappedCollisionWorld(MujocoBackend& backend, const std::vector<LeftOutBox>& left_out,
                                    size_t* octomap_points, const std::vector<SensorScan>& also) {
  return MappedCollisionWorld(backend.world(), backend, left_out, octomap_points, also);
}

SensorScan TrayProductsScan(const SceneSegmentation& scene, const Pose& X_BC) {
  SensorScan scan;
  scan.sensor_B = X_BC.translation();
  for (const Points& cluster : scene.clusters)
    for (const Eigen::Vector3f& p : cluster) scan.points_B.push_back(p.cast<double>());
  return scan;
}

CollisionWorld MappedCollisionWorld(const World& cell, RobotBackend& robot, const std::vector<LeftOutBox>& left_out,
                                    size_t* octomap_points, const std::vector<SensorScan>& also) {
  auto world = SceneCollisionWorld(cell);
  if (!world.ok()) throw RestockError(world.error());
  bool has_workspace = false;
  for (const auto& c : robot.Info().cameras) has_workspace = has_workspace || c.name == "workspace";
  size_t points = 0;
  if (has_workspace) {
    CameraOctomapConfig config;
    config.left_out = left_out;
    config.also = also;
    // Stock the scenario marks unmapped is cut from the cloud too, grown as the target's box.
    for (const LeftOutBox& b : UnmappedStock(cell, kLeftOutPadding)) config.left_out.push_back(b);
    auto joints = robot.ReadJointState();
    if (!joints.ok()) throw RestockError(joints.error());
    const VecX q = Eigen::Map<const VecX>(joints.value().position_rad.data(), static_cast<Eigen::Index>(joints.value().position_rad.size()));
    auto kept = UpdateOctomapFromCamera(world.value(), robot, "workspace", q, config);
    if (!kept.ok()) throw RestockError(kept.error());
    points = kept.value();
  } else {
    std::cerr << "restock: the scenario has no 'workspace' camera: planning without an OctoMap (products unseen)\n";
  }
  if (octomap_points) *octomap_points = points;
  return std::move(world).value();
}

JointPlannerOptions TaskPlannerOptions(uint64_t seed, const BudgetSpec& budget, double carried_tilt_deg) {
  if (!(carried_tilt_deg >= 0 && carried_tilt_deg <= 180))
    ThrowInvalid("the carried tilt bound must lie in [0, 180] deg, not " + std::to_string(carried_tilt_deg));
  JointPlannerOptions po;
  po.seed = seed;
  po.budget = budget;
  po.validity.carried_tilt_rad = std::min(M_PI, carried_tilt_deg * M_PI / 180);
  po.validity.carried_hold_n = kCarriedHoldN;
  return po;
}

Expected<TimedTask> PlanTimedTask(CollisionWorld& world, const TaskRequest& request, uint64_t seed) {
  JointPlannerOptions po;
  po.seed = seed;
  // The grasp and reactive trials' fixture plan, as the task's plan was before its clearance margin (collision-free only, STOMP's
  // own trajectory), so that their recorded tables stay comparable: a 5 mm margin and shortcuts
  // give the carry other accelerations, and with them other grip forces.
  po.validity.margin_m = 0;
  po.smooth = false;
  auto planner = MakeJointPlanner("STOMP", world, po);
  if (!planner.ok()) return planner.error();
  auto plan = PlanTask(world, request, planner.value());
  if (!plan.ok()) return plan.error();
  auto limits = ChainMotionLimits(world.chain(), kTimeToFullSpeedS);
  if (!limits.ok()) return limits.error();
  auto timed = TimeTaskPlan(plan.value(), limits.value());
  if (!timed.ok()) return timed.error();
  return TimedTask{std::move(plan).value(), std::move(timed).value()};
}

VecX ArmJoints(const World& world) {
  const auto& adr = world.ids().arm_qpos;
  VecX q(adr.size());
  for (size_t i = 0; i < adr.size(); ++i) q[i] = world.data()->qpos[adr[i]];
  return q;
}

TaskRequest ShelfTaskRequest(const World& world, const SerialChain& chain, const ProductSpec& spec, const Pose& X_BO,
                             const Vec3& place_B, const VecX& q_start) {
  TaskRequest request;
  request.q_start = q_start;
  request.product = spec;
  request.X_BO_product = X_BO;
  request.place_point_B = place_B;
  request.place_approach_B = -Vec3::UnitX();
  request.place_behind_front_m = world.layout().shelf_front_x - place_B.x();  // the shelf opens towards +x
  request.tcp_frame = chain.FrameIndex(world.robot().tcp_site).value();
  request.ik_seed = world.scenario().seed;
  return request;
}

Expected<TimedTaskPlan> TimeShelfTask(const SerialChain& chain, const ProductSpec& spec, const TaskPlan& plan,
                                      int tcp_frame, double gripper_max_force_n) {
  auto limits = ChainMotionLimits(chain, kTimeToFullSpeedS);
  if (!limits.ok()) return limits.error();
  auto load = HeldLoadOf(spec, plan);
  if (!load.ok()) return load.error();
  const LimitSurface& ls = DefaultPadLimitSurface();
  CarryTimingConfig config;
  config.max_normal_force_n = gripper_max_force_n;
  return TimeTaskPlan(
      plan, limits.value(), 0.02,
      [&](const QuinticTrajectory& carry) {
        return TimeCarry(chain, tcp_frame, carry, limits.value(), load.value(), ls, config);
      },
      PathTiming::kTimeOptimal);
}

void ShowArmAt(World& world, const VecX& q) {
  const auto& adr = world.ids().arm_qpos;
  if (q.size() != static_cast<long>(adr.size()) || !q.allFinite())
    throw RestockError(MakeError(ErrorCode::kInvalidArgument, "show arm: " + std::to_string(q.size()) +
                                                                  " joint values for " + std::to_string(adr.size()) +
                                                                  ", or a NaN"));
  for (size_t i = 0; i < adr.size(); ++i) world.data()->qpos[adr[i]] = q[i];
  mj_forward(world.model(), world.data());
}

Expected<std::vector<ShelfGap>> FreeShelfGaps(const World& world, int board, const std::vector<ShelfGap>& also_taken) {
  const FixtureLayout& L = world.layout();
  if (board < 0 || board >= static_cast<int>(L.shelf_board_z.size()))
    return MakeError(ErrorCode::kInvalidArgument, "shelf board " + std::to_string(board) + " does not exist (0.." +
                                                      std::to_string(L.shelf_board_z.size() - 1) + ")");
  // Occupied stretches: each stocked product's bounding box as placed, projected on y.
  std::vector<ShelfGap> taken;
  for (const auto& p : world.scenario().shelf) {
    if (!p.X_BO || std::fabs(p.X_BO->translation().z() - L.shelf_board_z[board]) > 0.05) continue;
    const Eigen::AlignedBox3d& b = SpecOf(p, world.scenario().catalogs).bounds;
    double lo = 1e9, hi = -1e9;
    for (int c = 0; c < 8; ++c) {
      const double y = (*p.X_BO * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).y();
      lo = std::min(lo, y), hi = std::max(hi, y);
    }
    taken.push_back({lo, hi});
  }
  taken.insert(taken.end(), also_taken.begin(), also_taken.end());
  std::sort(taken.begin(), taken.end(), [](const ShelfGap& a, const ShelfGap& b) { return a.y_min < b.y_min; });
  std::vector<ShelfGap> gaps;
  double from = -L.shelf_width / 2;
  for (const auto& t : taken) {
    if (t.y_min > from) gaps.push_back({from, t.y_min});
    from = std::max(from, t.y_max);
  }
  if (L.shelf_width / 2 > from) gaps.push_back({from, L.shelf_width / 2});
  return gaps;
}

// A place computed from a gap's end fits it exactly; rounding must not refuse it (ours: 1 um).
constexpr double kFitTolerance = 1e-6;

Expected<Vec3> ShelfPlacePoint(const World& world, int board, double radius_m, std::optional<double> y,
                               double depth_m, const std::vector<ShelfGap>& also_taken) {
  auto gaps = FreeShelfGaps(world, board, also_taken);
  if (!gaps.ok()) return gaps.error();
  const FixtureLayout& L = world.layout();
  if (!(depth_m >= radius_m && depth_m <= L.shelf_depth - radius_m))
    return MakeError(ErrorCode::kInvalidArgument, "shelf place: depth " + std::to_string(depth_m) +
                                                      " m leaves no room for a product of radius " +
                                                      std::to_string(radius_m) + " m");
  const auto at = [&](double yy) { return Vec3(L.shelf_front_x - depth_m, yy, L.shelf_board_z[board]); };
  if (y) {
    for (const auto& g : gaps.value())
      if (*y - radius_m >= g.y_min - kFitTolerance && *y + radius_m <= g.y_max + kFitTolerance) return at(*y);
    return MakeError(ErrorCode::kInvalidArgument, "shelf place: y " + std::to_string(*y) + " on board " +
                                                      std::to_string(board) + " overlaps a stocked product or a side");
  }
  const ShelfGap* widest = nullptr;
  for (const auto& g : gaps.value())
    if (!widest || g.width() > widest->width()) widest = &g;
  if (!widest || widest->width() < 2 * radius_m)
    return MakeError(ErrorCode::kNotFound, "shelf place: no gap on board " + std::to_string(board) + " fits a " +
                                               std::to_string(2 * radius_m) + " m wide product");
  return at(0.5 * (widest->y_min + widest->y_max));
}

}  // namespace restock

namespace restock {

Expected<Vec3> ShelfPlaceBesideStock(const World& world, int board, double radius_m, double depth_m,
                                     const std::vector<ShelfGap>& also_taken) {
  auto gaps = FreeShelfGaps(world, board, also_taken);
  if (!gaps.ok()) return gaps.error();
  const double end = world.layout().shelf_width / 2 - 1e-9;
  // The row goes on from the product placed last, while there is room beside it.
  if (!also_taken.empty())
    for (const auto& g : gaps.value())
      if (std::fabs(g.y_min - also_taken.back().y_max) < 1e-6 && g.width() >= 2 * radius_m)
        return ShelfPlacePoint(world, board, radius_m, g.y_min + radius_m, depth_m, also_taken);
  const ShelfGap* best = nullptr;
  for (const auto& g : gaps.value())
    if ((g.y_min > -end || g.y_max < end) && g.width() >= 2 * radius_m && (!best || g.width() > best->width())) best = &g;
  if (!best) return ShelfPlacePoint(world, board, radius_m, std::nullopt, depth_m, also_taken);
  const double y = best->y_min > -end ? best->y_min + radius_m : best->y_max - radius_m;
  return ShelfPlacePoint(world, board, radius_m, y, depth_m, also_taken);
}

std::vector<Expected<Vec3>> RowPlaces(const World& world, int board, const std::vector<const ProductSpec*>& specs) {
  std::vector<Expected<Vec3>> places;
  std::vector<ShelfGap> kept;
  for (const ProductSpec* spec : specs) {
    if (!spec) ThrowInvalid("shelf row: a product without a spec");
    const double radius = spec->FootprintRadius() + kPlaceSideClearance;
    places.push_back(ShelfPlaceBesideStock(world, board, radius, kPlaceDepth, kept));
    if (places.back().ok()) kept.push_back({places.back().value().y() - radius, places.back().value().y() + radius});
  }
  return places;
}

}  // namespace restock

namespace restock {

bool WithinArmReach(const World& world, const std::string& instance, double approach_m) {
  auto chain = ArmChain(world);
  if (!chain.ok()) throw RestockError(chain.error());
  const int tcp = chain.value().FrameIndex(world.robot().tcp_site).value();
  const auto truths = TrueProductPoses(world);
  const auto specs = TrueProductSpecs(world);
  for (size_t i = 0; i < truths.size(); ++i) {
    if (truths[i].instance != instance) continue;
    auto grasps = GraspCandidates(*specs[i], UprightEquivalent(*specs[i], truths[i].X_BO));
    if (!grasps.ok()) return false;
    for (const auto& g : grasps.value()) {
      Pose X_pre = g.X_BG;
      X_pre.translation() -= approach_m * g.X_BG.linear().col(0);
      if (SolveIk(chain.value(), tcp, g.X_BG, ArmJoints(world)).ok() && SolveIk(chain.value(), tcp, X_pre, ArmJoints(world)).ok())
        return true;
    }
    return false;
  }
  ThrowInvalid("no product instance '" + instance + "' in the world");
}

}  // namespace restock
