#include "sim/task/reach_map.h"

#include <cmath>

#include "core/planning/task_planner.h"
#include "sim/task/planning_scene.h"

namespace restock {
namespace {

// A collision world per thread: its FCL state is not shared across threads.
CollisionWorld FixturesOnly(const World& world) {
  auto collision = SceneCollisionWorld(world);
  if (!collision.ok()) throw RestockError(collision.error());
  return std::move(collision).value();
}

}  // namespace

Status CanTakeAndPlace(CollisionWorld& collision, const World& world, const ProductSpec& spec, const Pose& X_BO,
                       const Vec3& place_B) {
  auto keyframes = PlanTaskKeyframes(collision, ShelfTaskRequest(world, collision.chain(), spec, X_BO, place_B, ArmJoints(world)));
  if (!keyframes.ok()) return keyframes.error();
  return Status::Ok();
}

std::vector<DeckReach> DeckReachMap(const World& world, const ProductSpec& spec, const Vec3& place_B, double step_m,
                                    int yaws, double margin_m) {
  if (!(step_m > 0) || yaws < 1) ThrowInvalid("reach map: the step must be positive and at least one yaw tried");
  const FixtureLayout& L = world.layout();
  const double x0 = L.tray_centre.x() - L.tray_length_x / 2, y0 = L.tray_centre.y() - L.tray_width_y / 2;
  const int nx = static_cast<int>(std::floor(L.tray_length_x / step_m + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor(L.tray_width_y / step_m + 1e-9)) + 1;
  const double r = spec.FootprintRadius() + margin_m;
  std::vector<DeckReach> map(static_cast<size_t>(nx) * ny);
#pragma omp parallel
  {
    CollisionWorld collision = FixturesOnly(world);
#pragma omp for schedule(dynamic)
    for (int k = 0; k < nx * ny; ++k) {
      DeckReach& cell = map[k];
      cell.x = x0 + (k / ny) * step_m;
      cell.y = y0 + (k % ny) * step_m;
      if (std::fabs(cell.x - L.tray_centre.x()) > L.tray_length_x / 2 - r ||
          std::fabs(cell.y - L.tray_centre.y()) > L.tray_width_y / 2 - r)
        continue;
      cell.yaws_ok = 0;
      for (int a = 0; a < yaws; ++a) {
        const Pose X_BO = PoseFromXyzYaw(Vec3(cell.x, cell.y, L.tray_top_z()), -M_PI / 2 + M_PI * a / yaws);
        cell.yaws_ok += CanTakeAndPlace(collision, world, spec, X_BO, place_B).ok();
      }
    }
  }
  return map;
}

std::vector<double> ShelfRowYs(const World& world, double step_m) {
  if (!(step_m > 0)) ThrowInvalid("shelf reach: the step must be positive");
  const FixtureLayout& L = world.layout();
  std::vector<double> ys;
  for (double y = -L.shelf_width / 2 + step_m / 2; y < L.shelf_width / 2; y += step_m) ys.push_back(y);
  return ys;
}

std::vector<bool> ShelfReachRow(const World& world, const ProductSpec& spec, const Pose& X_BO, int board, double step_m) {
  const FixtureLayout& L = world.layout();
  if (board < 0 || board >= static_cast<int>(L.shelf_board_z.size()))
    ThrowInvalid("shelf reach: no board " + std::to_string(board));
  const std::vector<double> ys = ShelfRowYs(world, step_m);
  std::vector<char> ok(ys.size(), 0);
#pragma omp parallel
  {
    CollisionWorld collision = FixturesOnly(world);
#pragma omp for schedule(dynamic)
    for (int j = 0; j < static_cast<int>(ys.size()); ++j) {
      const Vec3 place(L.shelf_front_x - kPlaceDepth, ys[j], L.shelf_board_z[board]);
      ok[j] = CanTakeAndPlace(collision, world, spec, X_BO, place).ok();
    }
  }
  return std::vector<bool>(ok.begin(), ok.end());
}

}  // namespace restock
