#include "core/catalog/product_catalog.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/catalog/product_assets.h"
#include "core/geometry/mesh.h"
#include "core/io/pcd_io.h"
#include "tests/build_paths.h"

namespace restock {
namespace {

constexpr double kGripperOpening = 0.055;  // paper, section 5

ProductCatalog Load(int set) {
  auto c = LoadCatalog(CatalogPath(restock::testing::AssetsDir(), set));
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
  return c.value();
}

TEST(ProductCatalogTest, SetOneHasTheSevenObjectsOfFigure2a) {
  const ProductCatalog c = Load(1);
  EXPECT_EQ(c.products.size(), 7u);
  for (const char* label : {"basin", "small_box", "coke_bottle", "handle_bottle", "spray_bottle",
                            "large_box", "glass"})
    EXPECT_NE(c.Find(label), nullptr) << label;
  // Products without symmetry carry their fixed grasp frame.
  for (const auto& p : c.products)
    if (p.symmetry == Symmetry::kNone) {
      EXPECT_TRUE(p.X_OG.has_value()) << p.label;
    }
}

TEST(ProductCatalogTest, SetTwoMatchesTheGripperConstraintsOfSection5) {
  const ProductCatalog c = Load(2);
  ASSERT_EQ(c.products.size(), 11u);
  for (const auto& p : c.products) {
    const bool graspable = p.label == "E" || p.label == "F" || p.label == "I" || p.label == "K";
    EXPECT_EQ(p.GraspWidth() < kGripperOpening, graspable) << p.label << " " << p.GraspWidth();
  }
  EXPECT_EQ(c.Find("K")->symmetry, Symmetry::kAxisymmetric);
  EXPECT_NEAR(c.Find("K")->GraspWidth(), 0.050, 0.002);  // "a diameter of about 50 mm"
  // C, D and F are the boxes with large faces: exactly they have a face over 0.04 m^2.
  for (const auto& p : c.products) {
    const Eigen::Vector3d s = p.bounds.sizes();
    const double largest = std::max({s.x() * s.y(), s.x() * s.z(), s.y() * s.z()});
    const bool large = p.label == "C" || p.label == "D" || p.label == "F";
    EXPECT_EQ(largest > 0.04, large) << p.label << " " << largest;
  }
}

// The depth camera's material holes read each product's surface; unnamed ones are matte.
TEST(ProductCatalogTest, SurfacesAreReadAndDefaultToMatte) {
  const ProductCatalog c = Load(2);
  EXPECT_DOUBLE_EQ(c.Find("H")->surface.specular, 0.7);
  EXPECT_DOUBLE_EQ(c.Find("G")->surface.albedo, 0.08);
  EXPECT_DOUBLE_EQ(c.Find("A")->surface.albedo, SurfaceOptics{}.albedo);
  EXPECT_DOUBLE_EQ(c.Find("A")->surface.specular, 0);
}

TEST(ProductCatalogTest, CommittedAssetsAreWhatTheGeneratorWrites) {
  // Regenerate set 2 into a scratch copy and compare with the committed files.
  const auto tmp = std::filesystem::temp_directory_path() / "restock_assets_test";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp / "products");
  std::filesystem::copy_file(CatalogPath(restock::testing::AssetsDir(), 2), tmp / "products" / "set2.yaml");
  auto scratch = LoadCatalog((tmp / "products" / "set2.yaml").string());
  ASSERT_TRUE(scratch.ok());
  ASSERT_TRUE(WriteProductAssets(scratch.value()).ok());
  const ProductCatalog committed = Load(2);
  for (const auto& p : scratch.value().products) {
    auto fresh = ReadStl(p.mesh_path);
    auto stored = ReadStl(committed.Find(p.label)->mesh_path);
    ASSERT_TRUE(fresh.ok() && stored.ok()) << p.label;
    EXPECT_EQ(fresh.value().vertices, stored.value().vertices) << p.label;
    auto fresh_pc = ReadPcd(p.pc_model_path);
    auto stored_pc = ReadPcd(committed.Find(p.label)->pc_model_path);
    ASSERT_TRUE(fresh_pc.ok() && stored_pc.ok()) << p.label;
    EXPECT_EQ(fresh_pc.value().points, stored_pc.value().points) << p.label;
  }
}

TEST(ProductCatalogTest, MalformedCatalogsNameFileProductAndField) {
  const auto path = (std::filesystem::temp_directory_path() / "restock_bad_catalog.yaml").string();
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    { std::ofstream(path) << text; }
    auto c = LoadCatalog(path);
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_NE(c.error().message.find(path), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find(needle), std::string::npos) << c.error().message;
  };
  const std::string head = "set: 9\nproducts:\n  - label: X\n    symmetry: box\n";
  expect_error(head + "    mass_kg: -1\n    friction: 0.5\n    parts: [{type: box, size: [1,1,1]}]\n",
               "products[0].mass_kg");
  expect_error(head + "    mass_kg: 1\n    friction: 0.5\n    parts: [{type: sphere}]\n",
               "'sphere'");
  expect_error(head + "    mass_kg: 1\n    friction: 0.5\n    parts: [{type: box, size: [1,1]}]\n",
               "products[0].parts[0].size");
  expect_error("set: 9\nproducts:\n  - label: Y\n    symmetry: none\n    mass_kg: 1\n    friction: 0.5\n"
               "    parts: [{type: box, size: [1,1,1]}]\n", "grasp_frame");
  expect_error(head + "    mass_kg: 1\n    friction: 0.5\n    surface: {albedo: 1.5}\n    parts: [{type: box, size: [1,1,1]}]\n",
               "products[0].surface.albedo");
  expect_error(head + "    mass_kg: 1\n    friction: 0.5\n    surface: {glossy: 1}\n    parts: [{type: box, size: [1,1,1]}]\n",
               "glossy");
  expect_error("set: 9\nproducts: [\n", "YAML syntax error");
}

}  // namespace
}  // namespace restock
