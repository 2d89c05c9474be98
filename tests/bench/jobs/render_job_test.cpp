// Runs the restock binary as a user would and checks what `render` writes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::RunRestock;
using restock::testing::FreshTempDir;
using restock::testing::Slurp;


TEST(RenderVerbTest, DefaultScenarioWritesEveryPictureAndTheSceneRecord) {
  const fs::path out = FreshTempDir("restock_render_verb_test");
  ASSERT_EQ(RunRestock("render --out " + out.string(), out.string() + ".log"), 0) << Slurp(out.string() + ".log");
  for (const char* f : {"colour_tray.png", "colour_workspace.png", "depth_tray.png", "depth_workspace.png",
                        "segmentation_tray.png", "segmentation_workspace.png", "cloud_tray_base.png",
                        "proximity_rays.png", "cloud_tray_camera.pcd", "cloud_tray_base.pcd",
                        "cloud_workspace_base.pcd", "scene.json", "world.xml"})
    EXPECT_TRUE(fs::exists(out / f) && fs::file_size(out / f) > 0) << f;
  const auto scene = nlohmann::json::parse(Slurp(out / "scene.json"));
  EXPECT_EQ(scene["products"].size(), 10u);  // 5 on the tray, 5 on the shelf
  EXPECT_EQ(scene["cameras"][0]["intrinsics"]["width"], 1280);
  EXPECT_EQ(scene["cameras"][0]["X_BC"]["matrix_row_major"].size(), 16u);
  // Section 2.3.4: nearest tray product about 0.3 m, farthest about 0.9 m from the tray camera.
  EXPECT_LT(scene["cameras"][0]["nearest_tray_product_m"].get<double>(), 0.6);
  EXPECT_LT(scene["cameras"][0]["farthest_tray_product_m"].get<double>(), 1.0);
}

TEST(RenderVerbTest, BadInputExitsWithAMessageNotACrash) {
  const fs::path log = fs::temp_directory_path() / "restock_render_bad.log";
  const fs::path bad = fs::temp_directory_path() / "restock_render_bad.yaml";
  { std::ofstream(bad) << "name: x\nseed: 1\nobject_set: 2\ntray: {products: [Q]}\n"; }
  EXPECT_EQ(RunRestock("render --scenario " + bad.string() + " --out /tmp/restock_unused", log), 2);
  EXPECT_NE(Slurp(log).find("unknown product 'Q'"), std::string::npos) << Slurp(log);
  EXPECT_NE(RunRestock("render", log), 0);  // --out is required
  EXPECT_NE(Slurp(log).find("--out"), std::string::npos);
  EXPECT_EQ(RunRestock("--help", log), 0);
  EXPECT_NE(Slurp(log).find("render"), std::string::npos);
}

}  // namespace
