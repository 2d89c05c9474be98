#include "sim/scenario/scenario.h"
#include "sim/task/scene_capture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include <mujoco/mujoco.h>

#include "core/common/yaml_fields.h"
#include "sim/sensors/ground_truth.h"
#include "tests/build_paths.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {


Scenario Placed(const std::string& path, std::optional<uint64_t> seed = {}) {
  Scenario s = LoadScenario(path, testing::AssetsPath());
  if (seed) OverrideSeed(s, *seed);
  PlaceProducts(s, LayoutFor(s));
  return s;
}

TEST(ScenarioTest, SameFileAndSeedGiveTheSameWorld) {
  const Scenario a = Placed(testing::DefaultScenePath()), b = Placed(testing::DefaultScenePath());
  ASSERT_EQ(a.tray.size(), b.tray.size());
  for (size_t i = 0; i < a.tray.size(); ++i)
    EXPECT_TRUE(a.tray[i].X_BO->isApprox(*b.tray[i].X_BO, 0.0)) << a.tray[i].instance;
  const Scenario c = Placed(testing::DefaultScenePath(), 8);
  EXPECT_FALSE(a.tray[0].X_BO->isApprox(*c.tray[0].X_BO, 1e-6));
}

TEST(ScenarioTest, PlacementKeepsTheMinimumDistanceAndTheTray) {
  const FixtureLayout L;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Scenario s = Placed(testing::DefaultScenePath(), seed);
    for (size_t i = 0; i < s.tray.size(); ++i) {
      const Vec3 p = s.tray[i].X_BO->translation();
      EXPECT_LE(std::fabs(p.x() - L.tray_centre.x()), L.tray_length_x / 2);
      EXPECT_LE(std::fabs(p.y() - L.tray_centre.y()), L.tray_width_y / 2);
      EXPECT_DOUBLE_EQ(p.z(), L.tray_top_z());
      for (size_t j = i + 1; j < s.tray.size(); ++j)
        EXPECT_GE((p - s.tray[j].X_BO->translation()).head<2>().norm(), s.min_distance_m - 1e-12);
    }
  }
}

// Bodies that first meet the lines of sight from the true tray camera to points on each tray
// product's axis (at 0.2, 0.5 and 0.9 of its height), by MuJoCo's own ray cast.
std::vector<std::vector<int>> FirstBodiesSeen(const World& w) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  const int cam = w.ids().camera[0];
  const Vec3 eye(d->cam_xpos[3 * cam], d->cam_xpos[3 * cam + 1], d->cam_xpos[3 * cam + 2]);
  const auto truths = TrueProductPoses(w);
  std::vector<std::vector<int>> seen(w.scenario().tray.size());
  for (size_t i = 0; i < seen.size(); ++i) {
    const double h = SpecOf(w.scenario().tray[i], w.scenario().catalogs).bounds.max().z();
    for (double f : {0.2, 0.5, 0.9}) {
      const Vec3 dir = (truths[i].X_BO * Vec3(0, 0, f * h) - eye).normalized();
      int geom = -1;
      mj_ray(m, d, eye.data(), dir.data(), nullptr, 1, -1, &geom);
      seen[i].push_back(geom < 0 ? -1 : m->geom_bodyid[geom]);
    }
  }
  return seen;
}

std::unique_ptr<World> SceneWorld(const std::string& file, uint64_t seed) {
  const WorldPaths paths = DefaultWorldPaths();
  Scenario s = LoadScenario(restock::testing::SourceDir() + "/scenes/" + file, paths.assets_dir);
  OverrideSeed(s, seed);
  auto w = World::Build(std::move(s), paths);
  w->Reset();
  return w;
}

TEST(ScenarioTest, RequireVisibleLeavesNoProductHiddenBehindAnother) {
  for (const char* file : {"bench_set1_easy.yaml", "bench_set2_easy.yaml"})
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto w = SceneWorld(file, seed);
      const auto seen = FirstBodiesSeen(*w);
      for (size_t i = 0; i < seen.size(); ++i)
        for (int body : seen[i])
          EXPECT_EQ(body, w->ids().products[i].body) << file << " seed " << seed << ": a line of sight to "
                                                     << w->ids().products[i].instance << " meets body " << body;
    }
  // The check can fail: a tall box between the camera and a small one hides it.
  const auto path = (std::filesystem::temp_directory_path() / "restock_hidden.yaml").string();
  std::ofstream(path) << "name: hidden\nseed: 1\nobject_set: 2\n"
                         "tray:\n  products: [{label: G, xy: [0.35, 0.0]}, {label: C, xy: [0.62, 0.0], yaw_deg: 90}]\n"
                         "  deck_size_m: [0.6, 1.0]\n  deck_near_x_m: 0.22\n"
                         "  require_visible: false\n"
                         "cameras:\n  tray: {position: [1.05, 0.0, 0.30], look_at: [0.45, 0.0, -0.15]}\n";
  const WorldPaths paths = DefaultWorldPaths();
  auto hidden = World::Build(LoadScenario(path, paths.assets_dir), paths);
  hidden->Reset();
  const auto seen = FirstBodiesSeen(*hidden);
  for (int body : seen[0]) EXPECT_EQ(body, hidden->ids().products[1].body);
}

// The paper-like benchmark scenes: every product of the set on the larger deck, the minimum
// distance kept, none wholly hidden (max_hidden_fraction 0.5), and some partly hidden.
TEST(ScenarioTest, PaperLikeScenesHoldTheWholeSetOnTheLargerDeckPartlyOccluded) {
  for (auto [file, count] : {std::pair<const char*, size_t>{"bench_set1.yaml", 7}, {"bench_set2.yaml", 11}}) {
    int partly_hidden = 0;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto w = SceneWorld(file, seed);
      const FixtureLayout& L = w->layout();
      EXPECT_DOUBLE_EQ(L.tray_length_x, 0.9);
      EXPECT_DOUBLE_EQ(L.tray_width_y, 1.3);
      EXPECT_NEAR(L.tray_centre.x() - L.tray_length_x / 2, 0.22, 1e-12);  // its deck_near_x_m
      const Scenario& s = w->scenario();
      ASSERT_EQ(s.tray.size(), count) << file;
      for (size_t i = 0; i < s.tray.size(); ++i) {
        const Vec3 p = s.tray[i].X_BO->translation();
        EXPECT_LE(std::fabs(p.x() - L.tray_centre.x()), L.tray_length_x / 2) << file << " " << seed;
        EXPECT_LE(std::fabs(p.y() - L.tray_centre.y()), L.tray_width_y / 2) << file << " " << seed;
        for (size_t j = i + 1; j < s.tray.size(); ++j)
          EXPECT_GE((p - s.tray[j].X_BO->translation()).head<2>().norm(), s.min_distance_m - 1e-12);
      }
      const auto seen = FirstBodiesSeen(*w);
      for (size_t i = 0; i < seen.size(); ++i) {
        const int own = std::count(seen[i].begin(), seen[i].end(), w->ids().products[i].body);
        EXPECT_GE(own, 1) << file << " seed " << seed << ": " << s.tray[i].instance << " is wholly hidden";
        partly_hidden += own < static_cast<int>(seen[i].size());
      }
      // The pipeline's PassThrough box follows the deck.
      const PipelineConfig c = PipelineConfigForWorld({}, *w);
      EXPECT_NEAR(c.pass_through.max.x() - c.pass_through.min.x(), L.tray_length_x - 0.03, 1e-9);
      EXPECT_NEAR(c.pass_through.max.y() - c.pass_through.min.y(), L.tray_width_y - 0.03, 1e-9);
    }
    EXPECT_GT(partly_hidden, 0) << file << ": occlusion is allowed, yet no line of sight is blocked";
  }
}

TEST(ScenarioTest, SameSeedGivesBitwiseIdenticalPhysics) {
  auto a = testing::BuildWorld(testing::DefaultScenePath(), 0.2);
  auto b = testing::BuildWorld(testing::DefaultScenePath(), 0.2);
  for (int i = 0; i < a->model()->nq; ++i) EXPECT_EQ(a->data()->qpos[i], b->data()->qpos[i]);
}

TEST(ScenarioTest, RobustnessCasesPlaceOccluderDistractorAndDuplicate) {
  const auto path = (std::filesystem::temp_directory_path() / "restock_robust.yaml").string();
  {
    std::ofstream(path) << "name: robust\nseed: 3\nobject_set: 2\n"
                           "tray:\n  products: [F, A]\n  duplicates: [{label: F, count: 1}]\n"
                           "  distractors: [{set: 1, label: glass}]\n  min_distance_m: 0.2\n"
                           "  deck_size_m: [0.6, 1.0]\n  deck_near_x_m: 0.22\n"
                           "  occlusion: {occluder: A, target: F}\n";
  }
  const Scenario s = Placed(path);
  ASSERT_EQ(s.tray.size(), 4u);
  Vec3 f = Vec3::Zero(), a = Vec3::Zero(), cam = s.cameras[0].position;
  for (const auto& p : s.tray) {
    if (p.instance == "F") f = p.X_BO->translation();
    if (p.instance == "A") { a = p.X_BO->translation(); EXPECT_EQ(p.role, "occluder"); }
  }
  EXPECT_EQ(s.tray[2].instance, "F#2");
  EXPECT_EQ(s.tray[3].instance, "distractor_glass");
  EXPECT_EQ(s.tray[3].set_id, 1);
  // The occluder stands on the line from the target towards the camera.
  const Eigen::Vector2d to_cam = (cam - f).head<2>().normalized(), to_occ = (a - f).head<2>().normalized();
  EXPECT_GT(to_cam.dot(to_occ), 0.999);
}

// Each malformed file gives an error that names the file, the field and the value.
struct BadCase {
  std::string name, yaml, field, value;
};

// gtest prints a parameter by its name rather than its bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadScenarioTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenarioTest, ErrorNamesFileFieldAndValue) {
  const BadCase& c = GetParam();
  const auto path = (std::filesystem::temp_directory_path() / ("restock_bad_" + c.name + ".yaml")).string();
  { std::ofstream(path) << c.yaml; }
  try {
    Scenario s = LoadScenario(path, testing::AssetsPath());
    PlaceProducts(s, LayoutFor(s));
    FAIL() << "no error for " << c.name;
  } catch (const RestockError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(c.field), std::string::npos) << m;
    EXPECT_NE(m.find(c.value), std::string::npos) << m;
  }
}

const std::string kHead = "name: bad\nseed: 1\nobject_set: 2\n";
INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenarioTest,
    ::testing::Values(
        BadCase{"syntax", kHead + "tray: [\n", "YAML syntax error", "line"},
        BadCase{"unknown_product", kHead + "tray:\n  products: [E, Z9]\n", "tray.products[1]", "'Z9'"},
        BadCase{"unknown_field", kHead + "tray:\n  products: [E]\n  min_distanse_m: 0.3\n",
                "tray.min_distanse_m", "unknown field"},
        BadCase{"negative_seed", "name: bad\nseed: -4\nobject_set: 2\ntray: {products: [E]}\n", "seed", "'-4'"},
        BadCase{"unknown_set", "name: bad\nseed: 1\nobject_set: 7\ntray: {products: [E]}\n", "object_set",
                "set7.yaml"},
        BadCase{"impossible", kHead + "tray:\n  products: [A, B, C, D, E, F, G]\n  min_distance_m: 0.5\n",
                "tray.min_distance_m", "7 products"},
        BadCase{"fovy", kHead + "tray: {products: [E]}\ncameras:\n  tray: {fovy_deg: 400}\n",
                "cameras.tray.fovy_deg", "400"},
        BadCase{"width", kHead + "tray: {products: [E]}\ncameras:\n  tray: {width: 8}\n", "cameras.tray.width",
                "8"},
        BadCase{"glare_lobe", kHead + "tray: {products: [E]}\ncameras:\n  tray: {noise: {specular_lobe_deg: 0}}\n",
                "cameras.tray.noise.specular_lobe_deg", "0"},
        BadCase{"vector_size", kHead + "tray: {products: [E]}\ncameras:\n  tray: {position: [1, 2]}\n",
                "cameras.tray.position", "3 numbers"},
        BadCase{"not_a_number", kHead + "tray: {products: [E], margin_m: wide}\n", "tray.margin_m", "'wide'"},
        BadCase{"timestep", kHead + "tray: {products: [E]}\nphysics: {timestep_s: 0.005}\n",
                "physics.timestep_s", "0.005"},
        BadCase{"unmapped", kHead + "tray: {products: [E]}\nshelf: [{board: 1, label: A, y: 0.0, unmapped: maybe}]\n",
                "shelf[0].unmapped", "maybe"},
        BadCase{"off_tray", kHead + "tray: {products: [{label: E, xy: [3.0, 0.0]}]}\n", "tray.products",
                "3.0"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(ScenarioTest, InitialJointsOutsideTheLimitsAreNamed) {
  const auto path = (std::filesystem::temp_directory_path() / "restock_bad_joints.yaml").string();
  { std::ofstream(path) << kHead << "tray: {products: [E]}\nrobot: {initial_joints_deg: [0, 120, 0, 0, 0, 0, 0]}\n"; }
  try {
    World::Build(LoadScenario(path, testing::AssetsPath()), DefaultWorldPaths());
    FAIL() << "no error for L at 120 deg";
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.initial_joints_deg[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("joint L at 120"), std::string::npos) << e.what();
  }
}

// Binary bytes, a deeply nested document and a bad value with control bytes: each an error that
// names the file, its message printable (no raw bytes reach a terminal or a log), never a crash.
TEST(ScenarioTest, HostileFilesGiveAPrintableErrorNamingTheFile) {
  const auto dir = std::filesystem::temp_directory_path();
  std::string binary;
  for (int i = 0; i < 512; ++i) binary += static_cast<char>((i * 37 + 11) % 256);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"binary", binary},
      {"nested", "name: deep\nseed: " + std::string(100000, '[') + std::string(100000, ']') + "\n"},
      {"control", "name: ctl\nseed: \"1\\x01\\x1b[2J\"\nobject_set: 2\n"},
  };
  for (const auto& [name, text] : files) {
    const std::string path = (dir / ("restock_hostile_" + name + ".yaml")).string();
    std::ofstream(path, std::ios::binary) << text;
    const std::string e = testing::ScenarioError(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_TRUE(std::all_of(e.begin(), e.end(), [](char c) { return c >= 0x20 && c < 0x7f; })) << e;
  }
}

// Resource limits: a scene asking for a million products, or a file too large to be a scene,
// fails while it is read, naming the field and the limit, before anything is built from it.
TEST(ScenarioTest, AMillionProductsOrAHugeFileFailFastNamingTheLimit) {
  const auto dir = std::filesystem::temp_directory_path();
  std::string many_labels, many_shelf;
  for (int i = 0; i < 100000; ++i) many_labels += (i ? ", " : "") + std::string("E");
  for (size_t i = 0; i <= kMaxListedProducts; ++i) many_shelf += "  - {board: 1, label: E, y: 0}\n";
  const std::string limit = "more than the limit of " + std::to_string(kMaxListedProducts);
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"listed", kHead + "tray: {products: [" + many_labels + "]}\n", "tray.products': 100000 entries, " + limit},
      {"counted", kHead + "tray: {products: random, count: 1000000}\n", "tray.count"},
      {"duplicated", kHead + "tray: {products: [E], duplicates: [{label: E, count: 1000000}]}\n",
       "tray.duplicates[0].count"},
      {"shelf", kHead + "tray: {products: [E]}\nshelf:\n" + many_shelf,
       "shelf': " + std::to_string(kMaxListedProducts + 1) + " entries, " + limit},
      {"huge", kHead + "# " + std::string(kMaxYamlBytes, 'x') + "\n", "over the limit of " + std::to_string(kMaxYamlBytes)},
  };
  for (const auto& [name, text, expected] : cases) {
    const std::string path = (dir / ("restock_limit_" + name + ".yaml")).string();
    std::ofstream(path, std::ios::binary) << text;
    const std::string e = testing::ScenarioError(path);
    EXPECT_NE(e.find(path), std::string::npos) << name << ": " << e;
    EXPECT_NE(e.find(expected), std::string::npos) << name << ": " << e;
  }
}

TEST(ScenarioTest, MissingMeshIsNamed) {
  // A scratch assets folder whose catalog points at meshes that were never generated.
  const auto tmp = std::filesystem::temp_directory_path() / "restock_nomesh";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp / "products");
  std::filesystem::copy_file(testing::AssetsPath() + "/products/set2.yaml", tmp / "products" / "set2.yaml");
  WorldPaths paths = DefaultWorldPaths();
  paths.assets_dir = tmp.string();
  try {
    World::Build(LoadScenario(testing::DefaultScenePath(), paths.assets_dir), paths);
    FAIL() << "no error for a missing mesh";
  } catch (const RestockError& e) {
    EXPECT_EQ(e.error().code, ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find((tmp / "products" / "set2").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(".stl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace restock
