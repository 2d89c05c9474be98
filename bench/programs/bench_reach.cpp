// Prints where the arm can take each target from the tray deck and where it can put it on the
// shelf, from ground truth (sim/task/reach_map.h): the measure a workcell's layout is chosen by
// (docs/world.md, "Reach"). Deck maps: one digit per spot, how many of the yaws tried plan; shelf
// rows: '#' where a place plans from a spot on the tray that every yaw reaches.
// A layout to try instead of the scenario's: --deck-x-m NEAR,FAR (the deck's edges along x),
// --deck-width-m W, --deck-top-z-m Z (base frame). --draw-seeds FIRST,COUNT instead prints, for
// each seed, how many of the scenario's tray draws the reach check rejects (sim/task/scene_draw.h).
//   bench_reach [--scenario FILE] [--products E,F,I,K] [--step-m 0.1] [--yaws 4] [--shelf-step-m 0.05]
//               [--deck-x-m NEAR,FAR] [--deck-width-m W] [--deck-top-z-m Z] [--draw-seeds FIRST,COUNT]
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/common/bench_output.h"
#include "bench/common/markdown_table.h"
#include "core/common/statistics.h"
#include "core/common/wall_clock.h"
#include "core/common/number_text.h"
#include "sim/scenario/repository_root.h"
#include "sim/task/planning_scene.h"
#include "sim/task/reach_map.h"
#include "sim/task/scene_draw.h"

using namespace restock;

namespace {

struct ReachOptions {
  std::string scenario = RepositoryRoot() + "/scenes/bench_task.yaml";
  std::string products = "E,F,I,K";
  double step_m = 0.1, shelf_step_m = 0.05;
  int yaws = 4;
  FixtureLayout layout;  // the scenario's deck size still applies unless --deck-x-m is given
  uint64_t first_seed = 0;
  int draw_seeds = 0;    // > 0: the draw report instead of the maps
  std::string layout_arguments;  // as typed, for the printed command
};

// "NEAR,FAR" as the deck's extent along x.
void SetDeckX(FixtureLayout& L, const std::string& text) {
  const std::vector<std::string> parts = SplitCommaList(text);
  if (parts.size() != 2) ThrowInvalid("bench_reach: --deck-x-m '" + text + "' is not NEAR,FAR");
  const double near_x = std::atof(parts[0].c_str()), far_x = std::atof(parts[1].c_str());
  if (!(far_x > near_x)) ThrowInvalid("bench_reach: --deck-x-m '" + text + "': FAR must exceed NEAR");
  L.tray_length_x = far_x - near_x;
  L.tray_centre.x() = (near_x + far_x) / 2;
}

// "FIRST,COUNT" as the seeds of the draw report.
void SetDrawSeeds(ReachOptions& o, const std::string& text) {
  const std::vector<std::string> parts = SplitCommaList(text);
  if (parts.size() != 2 || std::atoi(parts[1].c_str()) < 1)
    ThrowInvalid("bench_reach: --draw-seeds '" + text + "' is not FIRST,COUNT with COUNT >= 1");
  o.first_seed = std::strtoull(parts[0].c_str(), nullptr, 10);
  o.draw_seeds = std::atoi(parts[1].c_str());
}

// Per seed, the draws the reach check rejected and why; then the totals.
void PrintDrawReport(const ReachOptions& o, const WorldPaths& paths) {
  std::ostringstream command;
  command << "bench_reach --scenario " << o.scenario << " --draw-seeds " << o.first_seed << "," << o.draw_seeds;
  PrintBenchHeader(std::cout, command.str(), "the draws do not depend on the thread count", {});
  MarkdownTable table{{"seed", "draw used", "rejected", "check [s]", "first rejection"}, {}};
  int rejected = 0, seeds_with_rejections = 0;
  std::vector<double> seconds;
  for (int k = 0; k < o.draw_seeds; ++k) {
    const auto t0 = WallClock::now();
    const Scenario s = LoadReachableScenario(o.scenario, o.first_seed + k, paths);
    seconds.push_back(SecondsSince(t0));
    rejected += static_cast<int>(s.rejected_draws.size());
    seeds_with_rejections += !s.rejected_draws.empty();
    table.rows.push_back({std::to_string(s.seed), std::to_string(s.layout_draw), std::to_string(s.rejected_draws.size()),
                          Fixed(seconds.back(), 1), s.rejected_draws.empty() ? "" : s.rejected_draws.front().substr(0, 110)});
  }
  PrintTable(std::cout, table);
  const Summary time = Summarize(seconds);
  std::cout << "\n" << rejected << " draws rejected over " << o.draw_seeds << " seeds (" << seeds_with_rejections
            << " seeds had one or more); check time per seed median " << Fixed(time.median, 1) << " s, p95 "
            << Fixed(time.p95, 1) << " s\n";
}

// The deck map as text, the far edge first (the view from the robot's side, y to the right).
void PrintDeckMap(const std::vector<DeckReach>& map, int yaws, const std::string& label) {
  std::vector<double> xs, ys;
  for (const DeckReach& c : map) {
    if (xs.empty() || c.x != xs.back()) xs.push_back(c.x);
    if (xs.size() == 1) ys.push_back(c.y);
  }
  std::cout << "\n" << label << ": yaws of " << yaws << " that plan; columns y = " << Fixed(ys.front(), 2)
            << " .. " << Fixed(ys.back(), 2) << " m\n";
  int spots = 0, some = 0, every = 0;
  for (size_t i = xs.size(); i-- > 0;) {
    std::string row;
    for (size_t j = 0; j < ys.size(); ++j) {
      const int n = map[i * ys.size() + j].yaws_ok;
      row += n < 0 ? ' ' : static_cast<char>('0' + std::min(n, 9));
      spots += n >= 0;
      some += n > 0;
      every += n == yaws;
    }
    std::cout << "  x = " << Fixed(xs[i], 2) << " |" << row << "|\n";
  }
  std::cout << "  " << spots << " spots on the deck, " << some << " reachable at some yaw, " << every << " at every yaw\n";
}

// The first spot nearest the deck's centre that every yaw reaches: where the shelf rows take from.
std::optional<Pose> EveryYawSpot(const std::vector<DeckReach>& map, int yaws, const FixtureLayout& L) {
  std::optional<Pose> best;
  double best_d = 1e9;
  for (const DeckReach& c : map) {
    const double d = std::hypot(c.x - L.tray_centre.x(), c.y - L.tray_centre.y());
    if (c.yaws_ok == yaws && d < best_d) {
      best_d = d;
      best = PoseFromXyzYaw(Vec3(c.x, c.y, L.tray_top_z()), 0);
    }
  }
  return best;
}

void PrintShelfRows(const World& world, const ProductSpec& spec, const Pose& X_BO, double step_m) {
  const FixtureLayout& L = world.layout();
  const std::vector<double> ys = ShelfRowYs(world, step_m);
  std::cout << "  shelf places from (" << Fixed(X_BO.translation().x(), 2) << ", " << Fixed(X_BO.translation().y(), 2)
            << "), y = " << Fixed(ys.front(), 3) << " .. " << Fixed(ys.back(), 3) << " m every " << step_m << " m:\n";
  for (int b = static_cast<int>(L.shelf_board_z.size()); b-- > 0;) {
    std::string row;
    for (bool ok : ShelfReachRow(world, spec, X_BO, b, step_m)) row += ok ? '#' : '.';
    std::cout << "  board " << b << " (z " << Fixed(L.shelf_board_z[b], 2) << ") |" << row << "|\n";
  }
}

ReachOptions ParseOptions(int argc, char** argv) {
  ReachOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--scenario") o.scenario = value;
    else if (key == "--products") o.products = value;
    else if (key == "--step-m") o.step_m = std::atof(value.c_str());
    else if (key == "--shelf-step-m") o.shelf_step_m = std::atof(value.c_str());
    else if (key == "--yaws") o.yaws = std::atoi(value.c_str());
    else if (key == "--deck-x-m") SetDeckX(o.layout, value);
    else if (key == "--deck-width-m") o.layout.tray_width_y = std::atof(value.c_str());
    else if (key == "--deck-top-z-m") o.layout.tray_centre.z() = std::atof(value.c_str());
    else if (key == "--draw-seeds") SetDrawSeeds(o, value);
    else ThrowInvalid("bench_reach: unknown option '" + key + "'");
    if (key.rfind("--deck", 0) == 0) o.layout_arguments += " " + key + " " + value;
  }
  if (argc % 2 == 0) ThrowInvalid(std::string("bench_reach: option '") + argv[argc - 1] + "' has no value");
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const ReachOptions o = ParseOptions(argc, argv);
  const WorldPaths paths = DefaultWorldPaths();
  if (o.draw_seeds > 0) {
    PrintDrawReport(o, paths);
    return 0;
  }
  Scenario scenario = LoadScenario(o.scenario, paths.assets_dir);
  if (o.layout_arguments.find("--deck-x-m") != std::string::npos)
    scenario.deck_size_m.reset();  // the layout given replaces the scenario's deck size
  const std::unique_ptr<World> world = World::Build(std::move(scenario), paths, o.layout);
  const FixtureLayout& L = world->layout();
  std::ostringstream command;
  command << "bench_reach --scenario " << o.scenario << " --products " << o.products << " --step-m " << o.step_m
          << " --yaws " << o.yaws << " --shelf-step-m " << o.shelf_step_m << o.layout_arguments;
  PrintBenchHeader(std::cout, command.str(), "the maps do not depend on the thread count",
                   {"deck " + Fixed(L.tray_length_x, 2) + " x " + Fixed(L.tray_width_y, 2) + " m centred at (" +
                    Fixed(L.tray_centre.x(), 2) + ", " + Fixed(L.tray_centre.y(), 2) + "), top at z " +
                    Fixed(L.tray_top_z(), 2) + " m; robot " + world->robot().file});
  const ProductCatalog& catalog = world->scenario().catalogs.front();
  for (const std::string& label : SplitCommaList(o.products)) {
    const ProductSpec* spec = catalog.Find(label);
    if (!spec) ThrowInvalid("bench_reach: --products: no product '" + label + "' in set " + std::to_string(catalog.set_id));
    auto place = ShelfPlacePoint(*world, 1, spec->FootprintRadius() + kPlaceSideClearance, std::nullopt, kPlaceDepth);
    if (!place.ok()) throw RestockError(place.error());
    const std::vector<DeckReach> map = DeckReachMap(*world, *spec, place.value(), o.step_m, o.yaws);
    PrintDeckMap(map, o.yaws, label + " (placed at board 1, y " + Fixed(place.value().y(), 2) + ")");
    if (const auto from = EveryYawSpot(map, o.yaws, L)) PrintShelfRows(*world, *spec, *from, o.shelf_step_m);
    else std::cout << "  no spot of the deck reaches every yaw: no shelf rows\n";
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_reach: " << e.what() << "\n";
  return 2;
}
