#include "core/io/mesh_formats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/catalog/product_catalog.h"
#include "core/io/model_files.h"
#include "tests/build_paths.h"

namespace restock {
namespace {

// A product-sized cylinder from our own mesher: the reference every format must give back.
TriangleMesh Reference() {
  ShapePart p;
  p.type = ShapePart::Type::kCylinder;
  p.radius = 0.033;
  p.height = 0.12;
  return PartMesh(p);
}

// %.9g writes every float so that it reads back bit for bit.
std::string Float(float v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.9g", v);
  return s;
}

std::string AsObj(const TriangleMesh& m) {
  std::string out = "# restock test\no cylinder\n";
  for (const auto& v : m.vertices) out += "v " + Float(v.x()) + " " + Float(v.y()) + " " + Float(v.z()) + "\n";
  out += "vn 0 0 1\nusemtl none\ns off\n";
  for (const auto& f : m.faces)
    out += "f " + std::to_string(f[0] + 1) + "//1 " + std::to_string(f[1] + 1) + "/1/1 " + std::to_string(f[2] + 1) + "\n";
  return out;
}

// The header every PLY below shares: normals and a colour the reader must read past, and an extra
// element after the faces.
std::string PlyHeader(const TriangleMesh& m, const std::string& format) {
  return "ply\nformat " + format + " 1.0\ncomment made by restock's test\nelement vertex " +
         std::to_string(m.vertices.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty double nx\nproperty uchar red\n"
         "element face " + std::to_string(m.faces.size()) +
         "\nproperty list uchar int vertex_indices\nproperty short flags\nelement edge 1\nproperty int vertex1\n"
         "property int vertex2\nend_header\n";
}

std::string AsAsciiPly(const TriangleMesh& m) {
  std::string out = PlyHeader(m, "ascii");
  for (const auto& v : m.vertices) out += Float(v.x()) + " " + Float(v.y()) + " " + Float(v.z()) + " 0.5 255\n";
  for (const auto& f : m.faces)
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " -7\n";
  return out + "0 1\n";
}

template <typename T>
void Put(std::string* out, T v, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out->append(raw, sizeof(T));
}

std::string AsBinaryPly(const TriangleMesh& m, bool big_endian) {
  std::string out = PlyHeader(m, big_endian ? "binary_big_endian" : "binary_little_endian");
  for (const auto& v : m.vertices) {
    for (int k = 0; k < 3; ++k) Put<float>(&out, v[k], big_endian);
    Put<double>(&out, 0.5, big_endian);
    Put<uint8_t>(&out, 255, big_endian);
  }
  for (const auto& f : m.faces) {
    Put<uint8_t>(&out, 3, big_endian);
    for (int k = 0; k < 3; ++k) Put<int32_t>(&out, f[k], big_endian);
    Put<int16_t>(&out, -7, big_endian);
  }
  Put<int32_t>(&out, 0, big_endian);
  Put<int32_t>(&out, 1, big_endian);
  return out;
}

void ExpectSameMesh(const Expected<TriangleMesh>& got, const TriangleMesh& want) {
  ASSERT_TRUE(got.ok()) << got.error().message;
  ASSERT_EQ(got.value().vertices.size(), want.vertices.size());
  ASSERT_EQ(got.value().faces.size(), want.faces.size());
  for (size_t i = 0; i < want.vertices.size(); ++i) ASSERT_EQ(got.value().vertices[i], want.vertices[i]) << "vertex " << i;
  for (size_t i = 0; i < want.faces.size(); ++i) ASSERT_EQ(got.value().faces[i], want.faces[i]) << "face " << i;
}

using Decoder = Expected<TriangleMesh> (*)(const std::string&, const std::string&);

// Each case (bytes, part of its error) is refused with an error naming `file` and the part.
void ExpectEachRefused(Decoder decode, const std::string& file,
                       const std::vector<std::pair<std::string, std::string>>& cases) {
  for (const auto& [bytes, want] : cases) {
    const auto mesh = decode(bytes, file);
    ASSERT_FALSE(mesh.ok()) << "accepted: " << bytes;
    EXPECT_NE(mesh.error().message.find("'" + file + "'"), std::string::npos) << mesh.error().message;
    EXPECT_NE(mesh.error().message.find(want), std::string::npos) << "want '" << want << "', got: " << mesh.error().message;
  }
}

TEST(MeshFormatsTest, ObjAndThreePlyEncodingsGiveBackTheMeshBitForBit) {
  const TriangleMesh m = Reference();
  ExpectSameMesh(DecodeObj(AsObj(m), "c.obj"), m);
  ExpectSameMesh(DecodePly(AsAsciiPly(m), "c.ply"), m);
  ExpectSameMesh(DecodePly(AsBinaryPly(m, false), "c.ply"), m);
  ExpectSameMesh(DecodePly(AsBinaryPly(m, true), "c.ply"), m);
}

// Quads with texture and normal indices, negative (relative) indices and CRLF line ends: a unit
// cube, 12 triangles of total area 6 (exact in floats).
TEST(MeshFormatsTest, ObjPolygonsAreFannedAndRelativeIndicesResolved) {
  std::string obj;
  for (int k = 0; k < 8; ++k) obj += "v " + std::to_string(k & 1) + " " + std::to_string((k >> 1) & 1) + " " + std::to_string(k >> 2) + "\r\n";
  obj += "vt 0 0\r\nf 1/1 3/1 4/1 2/1\r\nf 5 6 8 7\r\nf 1//1 2//1 6//1 5//1\r\nf -5 -1 -2 -6\r\nf 1 5 7 3\r\nf 2 4 8 6\r\n";
  const auto mesh = DecodeObj(obj, "cube.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  EXPECT_EQ(mesh.value().faces.size(), 12u);
  EXPECT_EQ(mesh.value().SurfaceArea(), 6.0);
  EXPECT_EQ(mesh.value().faces[6], Eigen::Vector3i(3, 7, 6));  // "f -5 -1 -2 -6" after 8 vertices
}

// Each broken file gives its own error, naming the file and what is wrong.
TEST(MeshFormatsTest, EachBrokenObjNamesTheFileLineAndFault) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "has no faces"},
      {v3, "has no faces"},
      {"v 0 0\n", "line 1: a vertex needs x y z"},
      {v3 + "f 1 2\n", "line 4: a face needs at least 3 corners"},
      {v3 + "f 1 2 x\n", "line 4: 'x' is not a vertex index"},
      {v3 + "f 0 1 2\n", "'0' is not a vertex index"},
      {v3 + "f -4 1 2\n", "'-4' is not a vertex index"},
      {v3 + "f 1 2 4\n", "face 0 indexes a missing vertex (the mesh has 3)"},
      {v3 + "v nan 0 0\nf 1 2 4\n", "vertex 3 is not finite"},
      {v3 + "v 1e39 0 0\n", "line 4: '1e39' is not a number"},
      {v3 + "f 1 2 3\nv 0 0 0" + std::string(1, '\0') + "\n", "line 5: a NUL byte"},
      {"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n", "all 1 faces have zero area"},
  };
  ExpectEachRefused(DecodeObj, "bad.obj", cases);
}

TEST(MeshFormatsTest, EachBrokenPlyNamesTheFileAndFault) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "no end_header"},
      {"solid x\n", "line 1: not a PLY file"},
      {"ply\nformat ascii 1.0\n", "no end_header"},
      {"ply\nformat ascii 2.0\nend_header\n", "line 2: expected 'format"},
      {"ply\nformat utf8 1.0\nend_header\n", "line 2: unknown format 'utf8'"},
      {"ply\nend_header\n", "line 2: end_header before any format line"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "line 3: a property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "line 3: expected 'element <name> <count>'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", "line 4: unknown property type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int i\nend_header\n", "bad list count type 'float'"},
      {"ply\nformat ascii 1.0\nsize 4\nend_header\n", "line 3: unknown header keyword 'size'"},
      {head + "end_header\n" + v3, "has no face element"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" + faces + v3, "has no x, y and z"},
      {head + "element face 1\nproperty int vertex_indices\nend_header\n" + v3 + "1\n", "must be a list"},
      {head + faces + v3 + "2 0 1\n", "record 0: a face of 2 corners"},
      {head + faces + v3 + "3 0 1\n", "list 'vertex_indices' ends early"},
      {head + faces + v3 + "3 0 1 -1\n", "vertex index -1"},
      {head + faces + v3 + "3 0 1 3\n", "face 0 indexes a missing vertex"},
      {head + faces + "0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n", "element 'vertex' record 1: property 'z' is missing or malformed"},
      {head + faces + "0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", "vertex 2 is not finite"},
      {head + faces + v3 + "300 0 1 2\n", "record 0: list 'vertex_indices' has a missing or impossible count"},
      {bin + faces + std::string(35, '\0'), "record 2: property 'z' is missing"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
       "property float z\n" + faces + std::string(100, '\0'),
       "element 'vertex' claims 1000000000000 records, more than the 100 bytes left can hold"},
  };
  ExpectEachRefused(DecodePly, "bad.ply", cases);
}

// A header claiming more vertices than the limit, with the bytes to hold them, is refused before
// any vertex is stored.
TEST(MeshFormatsTest, AMeshOverTheVertexLimitIsRefusedBeforeItIsRead) {
  const uint64_t n = kMaxMeshVertices + 1;
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                    "\nproperty uchar x\nproperty uchar y\nproperty uchar z\nelement face 0\n"
                    "property list uchar int vertex_indices\nend_header\n";
  ply.resize(ply.size() + 3 * n, '\0');
  const auto mesh = DecodePly(ply, "huge.ply");
  ASSERT_FALSE(mesh.ok());
  EXPECT_NE(mesh.error().message.find("more than 20000000 vertices"), std::string::npos) << mesh.error().message;
}

// Random bytes, alone or behind a valid header, are errors and never a crash.
TEST(MeshFormatsTest, RandomBytesAreErrorsNotCrashes) {
  std::mt19937_64 rng(14);
  const TriangleMesh m = Reference();
  const std::vector<std::string> fronts = {"", AsObj(m).substr(0, 200), PlyHeader(m, "ascii"),
                                           PlyHeader(m, "binary_little_endian")};
  int errors = 0;
  for (int k = 0; k < 400; ++k) {
    std::string bytes = fronts[k % fronts.size()];
    const size_t n = rng() % 600;
    for (size_t i = 0; i < n; ++i) bytes.push_back(static_cast<char>(rng()));
    errors += !DecodeObj(bytes, "r.obj").ok();
    errors += !DecodePly(bytes, "r.ply").ok();
  }
  // Random bytes have no valid faces of positive area in practice: every decode is an error.
  EXPECT_EQ(errors, 800);
}

// The fuzz targets' seeds (tests/fuzz/corpus/) are valid meshes, so fuzzing starts from inside:
// a unit cube (area 6) and a tetrahedron of 0.1 m legs (area 3 x 0.005 + sqrt(3)/2 x 0.01).
TEST(MeshFormatsTest, TheFuzzSeedsAreValidMeshes) {
  const std::string corpus = restock::testing::SourceDir() + "/tests/fuzz/corpus/";
  const auto cube = ReadMeshFile(corpus + "obj/cube.obj");
  ASSERT_TRUE(cube.ok()) << cube.error().message;
  EXPECT_EQ(cube.value().SurfaceArea(), 6.0);
  for (const char* name : {"ascii.ply", "little_endian.ply", "big_endian.ply"}) {
    const auto tet = ReadMeshFile(corpus + "ply/" + name);
    ASSERT_TRUE(tet.ok()) << tet.error().message;
    EXPECT_NEAR(tet.value().SurfaceArea(), 0.015 + std::sqrt(3.0) / 2 * 0.01, 1e-8) << name;  // float vertices
  }
}

// Files go by their extension; a missing or unknown one is named.
TEST(MeshFormatsTest, ReadMeshFileReadsEachFormatFromDisk) {
  const TriangleMesh m = Reference();
  const auto dir = std::filesystem::temp_directory_path() / "restock_mesh_formats";
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"a.obj", AsObj(m)}, {"b.PLY", AsBinaryPly(m, false)}};
  for (const auto& [name, bytes] : files) {
    std::ofstream((dir / name).string(), std::ios::binary) << bytes;
    ExpectSameMesh(ReadMeshFile((dir / name).string()), m);
  }
  ASSERT_TRUE(WriteStl(m, (dir / "c.stl").string()).ok());
  const auto stl = ReadMeshFile((dir / "c.stl").string());
  ASSERT_TRUE(stl.ok());
  EXPECT_NEAR(stl.value().SurfaceArea(), m.SurfaceArea(), 1e-7);
  const auto missing = ReadMeshFile((dir / "none.obj").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("none.obj"), std::string::npos);
  const auto unknown = ReadMeshFile((dir / "d.off").string());
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("unknown extension"), std::string::npos);
}

}  // namespace
}  // namespace restock
