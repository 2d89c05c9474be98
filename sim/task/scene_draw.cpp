#include "sim/task/scene_draw.h"

#include <algorithm>

#include "sim/judge/scoring.h"
#include "sim/task/planning_scene.h"
#include "sim/task/reach_map.h"

namespace restock {

std::vector<std::string> DefaultTargets(const Scenario& s) {
  std::vector<std::string> out;
  for (const auto& p : s.tray)
    if (Graspable(SpecOf(p, s.catalogs))) out.push_back(p.label);
  return out;
}

Status CheckDrawReachable(const World& world, int board) {
  const Scenario& s = world.scenario();
  std::vector<const ProductPlacement*> targets;
  std::vector<const ProductSpec*> specs;
  for (const auto& p : s.tray) {
    if (!Graspable(SpecOf(p, s.catalogs))) continue;
    if (!p.X_BO) ThrowInvalid("reach check: '" + p.instance + "' has no pose yet (PlaceProducts first)");
    targets.push_back(&p);
    specs.push_back(&SpecOf(p, s.catalogs));
  }
  const std::vector<Expected<Vec3>> places = RowPlaces(world, board, specs);
  std::vector<std::string> taken;  // the targets before this one: on the shelf by its turn
  for (size_t k = 0; k < targets.size(); ++k) {
    const auto& p = *targets[k];
    auto collision = SceneCollisionWorld(world);
    if (!collision.ok()) return collision.error();
    // Every other product where it stands at this target's turn: the tray less the targets before
    // it, with the map's clearance; the stock as it is (places keep their own 2 cm beside it).
    AddTrueProductBoxes(collision.value(), world, [&](const ProductTruth& t) {
      return t.role != "shelf" && t.instance != p.instance &&
             std::find(taken.begin(), taken.end(), t.instance) == taken.end();
    }, kDrawCheckClearance);
    AddTrueProductBoxes(collision.value(), world, [](const ProductTruth& t) { return t.role == "shelf"; });
    if (!places[k].ok()) return MakeError(places[k].error().code, "'" + p.instance + "': " + places[k].error().message);
    if (Status ok = CanTakeAndPlace(collision.value(), world, *specs[k], *p.X_BO, places[k].value()); !ok.ok())
      return MakeError(ok.error().code, "'" + p.instance + "' at (" + std::to_string(p.X_BO->translation().x()) + ", " +
                                            std::to_string(p.X_BO->translation().y()) + "): " + ok.error().message);
    taken.push_back(p.instance);
  }
  return Status::Ok();
}

Scenario ResolveReachableDraw(Scenario scenario, const WorldPaths& paths) {
  scenario.layout_draw = 0;
  scenario.rejected_draws.clear();
  if (!scenario.reach_check) return scenario;
  for (int draw = 0; draw < kMaxLayoutDraws; ++draw) {
    Scenario attempt = scenario;
    attempt.layout_draw = draw;
    const auto world = World::Build(attempt, paths);
    const Status ok = CheckDrawReachable(*world);
    if (ok.ok()) return attempt;
    scenario.rejected_draws.push_back("draw " + std::to_string(draw) + ": " + ok.error().message);
  }
  ThrowInvalid(scenario.file + " (seed " + std::to_string(scenario.seed) + "): no tray draw of " +
               std::to_string(kMaxLayoutDraws) + " lets the arm take every target and place it on board " +
               std::to_string(kCheckedBoard) + "; the last: " + scenario.rejected_draws.back() +
               " (the layout or the shelf stock leaves no room; docs/world.md, Reach)");
}

Scenario LoadReachableScenario(const std::string& path, std::optional<uint64_t> seed, const WorldPaths& paths) {
  Scenario scenario = LoadScenario(path, paths.assets_dir);
  if (seed) OverrideSeed(scenario, *seed);
  return ResolveReachableDraw(std::move(scenario), paths);
}

}  // namespace restock
