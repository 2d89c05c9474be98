// Runs `restock recognize` as a user would: on a simulated scene, and on a recorded cloud.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/build_paths.h"
#include "tests/cli/run_restock.h"

namespace {

namespace fs = std::filesystem;
using restock::testing::RunRestock;
using restock::testing::FreshTempDir;
using restock::testing::Slurp;


const std::string kRoot = restock::testing::SourceDir();

TEST(RecognizeVerbTest, SimulatedAndRecordedRunsFindTheSameProduct) {
  const fs::path dir = FreshTempDir("restock_recognize_verb_test");
  // The simulated scene, its pictures and result.json. E, 0.57 m away: a recorded capture has no
  // extrinsics, so its PassThrough box is wide (0.1-2.5 m ahead), and the products 0.3 m from
  // the camera (K, I) are then lost (docs/perception.md, known limits). The scene is the default
  // one on the earlier, larger deck, where that path was checked; on today's default scene the
  // wide box loses E and F too (the same known limit).
  const std::string scene = " --scenario " + kRoot + "/tests/data/default_earlier_deck.yaml";
  ASSERT_EQ(RunRestock("recognize" + scene + " --target E --method fast --out " + (dir / "sim").string(), dir.string() + "_sim.log"), 0)
      << Slurp(dir.string() + "_sim.log");
  for (const char* f : {"result.json", "stage1_scene.png", "stage2_pass_through.png", "stage3_plane_removed.png",
                        "stage4_clusters.png", "model_sampled.png", "model_prepared.png", "alignment_opransac.png",
                        "alignment_icp.png"})
    EXPECT_TRUE(fs::exists(dir / "sim" / f)) << f;
  const auto sim = nlohmann::json::parse(Slurp(dir / "sim" / "result.json"));
  EXPECT_TRUE(sim["recognized"].get<bool>());
  EXPECT_EQ(sim["T_base_object"].size(), 16u);
  // The same scene's camera-frame cloud, as a recorded capture, against the set's model folder.
  ASSERT_EQ(RunRestock("render" + scene + " --out " + (dir / "render").string(), dir.string() + "_render.log"), 0);
  ASSERT_EQ(RunRestock("recognize --cloud " + (dir / "render" / "cloud_tray_camera.pcd").string() + " --models " +
                           kRoot + "/assets/products/set2 --target E --method fast --out " + (dir / "rec").string(),
                       dir.string() + "_rec.log"),
            0)
      << Slurp(dir.string() + "_rec.log");
  const auto rec = nlohmann::json::parse(Slurp(dir / "rec" / "result.json"));
  EXPECT_TRUE(rec["recognized"].get<bool>());
  // Both answers are one pose up to E's symmetry (a box: half turns about its axes): the centre,
  // 95 mm up E's 190 mm height (set2.yaml), agrees within twice the 2 mm the pipeline achieves
  // per estimate.
  auto centroid = [](const nlohmann::json& T) {
    std::array<double, 3> c{};
    for (int r = 0; r < 3; ++r) c[r] = T[4 * r + 3].get<double>() + 0.095 * T[4 * r + 2].get<double>();
    return c;
  };
  const auto a = centroid(rec["T_camera_object"]), b = centroid(sim["T_camera_object"]);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(a[r], b[r], 0.004) << r;
}

// G is in the default scene's catalog but not on its tray. Without the identity check the best
// wrong cluster clears delta_fit and G is "found"; with it (the default) another model explains
// that cluster better, and G is not recognized.
TEST(RecognizeVerbTest, AnAbsentTargetIsRejectedByTheIdentityCheck) {
  const fs::path dir = FreshTempDir("restock_recognize_absent");
  fs::create_directories(dir);
  ASSERT_EQ(RunRestock("recognize --target G --out " + (dir / "on").string(), dir / "on.log"), 0)
      << Slurp(dir / "on.log");
  const auto on = nlohmann::json::parse(Slurp(dir / "on" / "result.json"));
  EXPECT_EQ(on["method"], "fast");  // the default: "paper" takes minutes on a real capture
  EXPECT_FALSE(on["judged"]["present"].get<bool>());
  EXPECT_FALSE(on["recognized"].get<bool>());
  ASSERT_TRUE(on.contains("rejected_for"));
  EXPECT_NE(on["rejected_for"]["model"], "G");
  EXPECT_GT(on["rejected_for"]["score"].get<double>(), on["score"].get<double>());
  std::ofstream(dir / "no_check.yaml") << "verify: {identity_check: false}\n";
  ASSERT_EQ(RunRestock("recognize --target G --method fast --config " + (dir / "no_check.yaml").string() + " --out " +
                           (dir / "off").string(), dir / "off.log"), 0)
      << Slurp(dir / "off.log");
  const auto off = nlohmann::json::parse(Slurp(dir / "off" / "result.json"));
  EXPECT_TRUE(off["recognized"].get<bool>());  // the false positive the check removes
  EXPECT_FALSE(off.contains("rejected_for"));
  EXPECT_DOUBLE_EQ(off["score"].get<double>(), on["score"].get<double>());  // the same choice, judged apart
}

TEST(RecognizeVerbTest, BadRecordedInputIsNamed) {
  const fs::path dir = fs::temp_directory_path() / "restock_recognize_bad";
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  // A cloud in millimetres.
  {
    std::ofstream f(dir / "mm.pcd");
    f << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         "POINTS 3\nDATA ascii\n100 200 800\n110 200 800\n100 210 805\n";
  }
  EXPECT_EQ(RunRestock("recognize --cloud " + (dir / "mm.pcd").string() + " --models " + kRoot +
                           "/assets/products/set2 --target K --out " + (dir / "out").string(), log), 2);
  EXPECT_NE(Slurp(log).find("millimetres"), std::string::npos) << Slurp(log);
  // No models, an unknown target, a missing model path.
  EXPECT_EQ(RunRestock("recognize --cloud " + (dir / "mm.pcd").string() + " --target K --out " + (dir / "out").string(), log), 2);
  EXPECT_NE(Slurp(log).find("--models"), std::string::npos) << Slurp(log);
  EXPECT_EQ(RunRestock("recognize --target Z --out " + (dir / "out").string(), log), 2);
  EXPECT_NE(Slurp(log).find("'Z'"), std::string::npos) << Slurp(log);
  EXPECT_EQ(RunRestock("recognize --cloud " + (dir / "mm.pcd").string() + " --models /nonexistent/models --target K --out " +
                           (dir / "out").string(), log), 2);
}

}  // namespace
