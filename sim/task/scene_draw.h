// The tray draw a run works on: the scenario's seed draws the products' poses, and a draw where the
// arm cannot take some target from the tray and put it on the shelf is drawn again (docs/world.md,
// "Reach"). A scene whose target the arm cannot reach tests nothing in perception, planning or
// control, so no verb runs one; every verb resolves the same draw from the same file and seed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "sim/world/world.h"

namespace restock {

constexpr int kMaxLayoutDraws = 40;  // ours: beyond this the scenario itself is infeasible
constexpr int kCheckedBoard = 1;     // the run's default board (TaskRunOptions::board)
// ours: the other tray products' true boxes are grown by the collision map's 1 cm cell and as much
// again of depth noise and calibration error. A grasp that passes a neighbour closer than that is one
// no robot mapping the tray can plan; a draw must leave the real robot a plannable grasp.
constexpr double kDrawCheckClearance = 0.02;

/// The tray labels a run takes when it is given none: every tray product the gripper spans, in the
/// scenario's order.
std::vector<std::string> DefaultTargets(const Scenario& scenario);

/// OK when, in this built world, the arm can take each default target from its true pose and put
/// it where the run would (ShelfPlaceBesideStock on `board`, the targets in order), against the
/// fixtures, the shelf stock's true boxes and those of the tray products still there at its turn
/// (the tray less the targets before it) grown by kDrawCheckClearance; otherwise the first target that cannot, with the keyframe
/// planner's reason.
Status CheckDrawReachable(const World& world, int board = kCheckedBoard);

/// The scenario with its draw resolved: `layout_draw` the first draw that passes
/// CheckDrawReachable, `rejected_draws` why each before it failed. A scenario with
/// `tray.reach_check: false` keeps draw 0 unchecked. Throws RestockError naming the file, seed and
/// the last reason when no draw of kMaxLayoutDraws passes.
Scenario ResolveReachableDraw(Scenario scenario, const WorldPaths& paths);

/// LoadScenario, the seed overridden when given, then ResolveReachableDraw: what every verb that
/// builds a scenario's world starts from.
Scenario LoadReachableScenario(const std::string& path, std::optional<uint64_t> seed, const WorldPaths& paths);

}  // namespace restock
