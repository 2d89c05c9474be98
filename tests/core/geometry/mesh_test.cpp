#include "core/geometry/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/catalog/product_catalog.h"

namespace restock {
namespace {

// Vertices are floats: ~6e-8 relative error on 0.1 m coordinates, so 1e-7 m^2 / m^3 bounds it.
constexpr double kFloatTol = 1e-7;

// Signed volume by the divergence theorem: positive for a closed mesh with outward faces.
double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& f : m.faces)
    v += m.vertices[f[0]].cast<double>().dot(
             m.vertices[f[1]].cast<double>().cross(m.vertices[f[2]].cast<double>())) / 6.0;
  return v;
}

ShapePart Cylinder(double r, double h) {
  ShapePart p;
  p.type = ShapePart::Type::kCylinder;
  p.radius = r;
  p.height = h;
  return p;
}

TEST(MeshTest, BoxHasExactVolumeAreaAndOutwardFaces) {
  ShapePart box;
  box.type = ShapePart::Type::kBox;
  box.size = Vec3(0.1, 0.06, 0.15);
  const TriangleMesh m = PartMesh(box);
  EXPECT_NEAR(SignedVolume(m), 0.1 * 0.06 * 0.15, kFloatTol);
  EXPECT_NEAR(m.SurfaceArea(), 2 * (0.1 * 0.06 + 0.1 * 0.15 + 0.06 * 0.15), kFloatTol);
  EXPECT_NEAR(m.Bounds().min().z(), 0.0, 1e-7);  // the base sits on the support plane
}

TEST(MeshTest, CylinderVolumeMatchesInscribedPolygonPrism) {
  const double r = 0.025, h = 0.16;
  const TriangleMesh m = PartMesh(Cylinder(r, h));
  // 48 segments: the inscribed polygon's area is (n/2) r^2 sin(2 pi / n).
  const double expected = 0.5 * 48 * r * r * std::sin(2 * M_PI / 48) * h;
  EXPECT_NEAR(SignedVolume(m), expected, kFloatTol);
}

TEST(MeshTest, StlRoundTripKeepsEveryTriangle) {
  const TriangleMesh m = PartMesh(Cylinder(0.03, 0.1));
  const std::string path = (std::filesystem::temp_directory_path() / "restock_mesh_test.stl").string();
  ASSERT_TRUE(WriteStl(m, path).ok());
  auto back = ReadStl(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().faces.size(), m.faces.size());
  EXPECT_NEAR(SignedVolume(back.value()), SignedVolume(m), kFloatTol);
}

TEST(MeshTest, ReadStlNamesTheMissingOrBrokenFile) {
  auto missing = ReadStl("/nonexistent/product.stl");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("/nonexistent/product.stl"), std::string::npos);
  const std::string path = (std::filesystem::temp_directory_path() / "restock_broken.stl").string();
  { std::ofstream(path) << "not an stl"; }
  auto broken = ReadStl(path);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, ErrorCode::kParseError);
}

TEST(MeshTest, CheckMeshNamesNonFiniteVerticesMissingIndicesAndNoSurface) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  EXPECT_TRUE(CheckMesh(m, "m.obj").ok());
  TriangleMesh nan = m;
  nan.vertices[1].y() = NAN;
  EXPECT_NE(CheckMesh(nan, "m.obj").error().message.find("m.obj': vertex 1 is not finite"), std::string::npos);
  TriangleMesh far = m;
  far.vertices[0].x() = 3e38f;  // finite, but its cross products would not be
  EXPECT_NE(CheckMesh(far, "m.obj").error().message.find("vertex 0 lies over 10000 m out"), std::string::npos);
  TriangleMesh missing = m;
  missing.faces.push_back({0, 2, 3});
  EXPECT_NE(CheckMesh(missing, "m.obj").error().message.find("face 1 indexes a missing vertex"), std::string::npos);
  TriangleMesh flat = m;
  flat.vertices[2] = {2, 0, 0};  // collinear: zero area
  flat.faces.push_back({0, 0, 1});
  EXPECT_NE(CheckMesh(flat, "m.obj").error().message.find("all 2 faces have zero area"), std::string::npos);
  TriangleMesh partly = m;
  partly.faces.push_back({0, 0, 1});  // one degenerate face among good ones is kept
  EXPECT_TRUE(CheckMesh(partly, "m.obj").ok());
  EXPECT_FALSE(CheckMesh(TriangleMesh{}, "m.obj").ok());
}

TEST(MeshTest, ABinaryStlWithANanVertexIsRefused) {
  const std::string path = (std::filesystem::temp_directory_path() / "restock_nan.stl").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << std::string(80, ' ');
    const uint32_t n = 1;
    out.write(reinterpret_cast<const char*>(&n), 4);
    const float data[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, NAN, 0};
    out.write(reinterpret_cast<const char*>(data), sizeof(data));
    out << std::string(2, '\0');
  }
  auto r = ReadStl(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("vertex 2 is not finite"), std::string::npos) << r.error().message;
}

TEST(MeshTest, SurfaceSamplesLieOnTheSurfaceAndRepeatForASeed) {
  const double r = 0.03, h = 0.1;
  const TriangleMesh m = PartMesh(Cylinder(r, h));
  const auto a = SampleSurface(m, 5000, 42);
  const auto b = SampleSurface(m, 5000, 42);
  const auto c = SampleSurface(m, 5000, 43);
  ASSERT_EQ(a.size(), 5000u);
  int on_caps = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    const Eigen::Vector3f& p = a[i].position;
    const bool cap = std::fabs(p.z()) < 1e-6 || std::fabs(p.z() - h) < 1e-6;
    on_caps += cap;
    // Side samples lie on the polygon: between its inscribed (apothem) and outer radius.
    if (!cap) {
      EXPECT_GE(std::hypot(p.x(), p.y()), r * std::cos(M_PI / 48) - 1e-6);
    }
    EXPECT_LE(std::hypot(p.x(), p.y()), r + 1e-6);
  }
  EXPECT_NE(a[0].position, c[0].position);
  // Uniform by area: the caps hold 2 pi r^2 of the 2 pi r (r + h) total, within 4 sigma.
  const double cap_fraction = r / (r + h);
  const double sigma = std::sqrt(cap_fraction * (1 - cap_fraction) / 5000);
  EXPECT_NEAR(on_caps / 5000.0, cap_fraction, 4 * sigma + 0.01);
}

}  // namespace
}  // namespace restock
