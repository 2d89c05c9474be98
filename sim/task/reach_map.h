// Where the arm can take a product from and put it to, from ground truth: the check a workcell's
// layout and a scene's draw must pass (docs/world.md, "Reach"). It plans what does not depend on
// perception or on the free motions' planner: a grasp whose pre-grasp the IK reaches without
// collision, the straight approach and lift, the pre-place, the release and the retreat
// (PlanTaskKeyframes), against the fixtures and whatever else the caller adds.
#pragma once

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/planning/collision_world.h"
#include "sim/world/world.h"

namespace restock {

/// OK when the arm, from its configuration in `world`, can take a product of `spec` standing at
/// X_BO (base frame, origin at its base centre) and place it with its base centre at `place_B`;
/// otherwise the keyframe planner's reason (which phase, which grasps were tried and why).
Status CanTakeAndPlace(CollisionWorld& collision, const World& world, const ProductSpec& spec, const Pose& X_BO,
                       const Vec3& place_B);

/// One spot of the tray deck: how many of the yaws tried could be taken (-1: the product does not
/// fit on the deck there).
struct DeckReach {
  double x = 0, y = 0;
  int yaws_ok = -1;
};

/// The deck on a grid of `step_m` from its corner (margin_m inside the rim), `yaws` yaws evenly
/// over half a turn each (a box's symmetry repeats the rest), every spot placed at `place_B`
/// against the fixtures alone. Row-major in x then y; the same on any thread count.
std::vector<DeckReach> DeckReachMap(const World& world, const ProductSpec& spec, const Vec3& place_B, double step_m,
                                    int yaws, double margin_m = 0.02);

/// For board `board`, every `step_m` along y between the shelf's sides (kPlaceDepth behind its
/// front): whether a product of `spec` taken from X_BO on the tray can be placed there.
std::vector<bool> ShelfReachRow(const World& world, const ProductSpec& spec, const Pose& X_BO, int board, double step_m);

/// The y of each ShelfReachRow entry.
std::vector<double> ShelfRowYs(const World& world, double step_m);

}  // namespace restock
