#include "core/geometry/mesh.h"

#include "core/common/file_bytes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace restock {

void TriangleMesh::Append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& f : other.faces) faces.push_back(f + Eigen::Vector3i::Constant(offset));
}

double TriangleMesh::SurfaceArea() const {
  double area = 0;
  for (const auto& f : faces)
    area += 0.5 * (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).norm();
  return area;
}

Eigen::AlignedBox3f TriangleMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Status WriteStl(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return MakeError(ErrorCode::kNotFound, "cannot write STL file '" + path + "'");
  char header[80] = "restock STL";
  out.write(header, sizeof(header));
  const uint32_t n = static_cast<uint32_t>(mesh.faces.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3f& a = mesh.vertices[f[0]];
    const Eigen::Vector3f& b = mesh.vertices[f[1]];
    const Eigen::Vector3f& c = mesh.vertices[f[2]];
    Eigen::Vector3f normal = (b - a).cross(c - a);
    if (normal.norm() > 0) normal.normalize();
    const float data[12] = {normal.x(), normal.y(), normal.z(), a.x(), a.y(), a.z(),
                            b.x(),      b.y(),      b.z(),      c.x(), c.y(), c.z()};
    out.write(reinterpret_cast<const char*>(data), sizeof(data));
    const uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
  if (!out) return MakeError(ErrorCode::kInternal, "write failed for STL file '" + path + "'");
  return Status::Ok();
}

namespace {

Expected<TriangleMesh> ParseAsciiStl(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  TriangleMesh mesh;
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3f v;
    if (!(in >> v.x() >> v.y() >> v.z()))
      return MakeError(ErrorCode::kParseError, "STL file '" + path + "': bad vertex line");
    mesh.vertices.push_back(v);
  }
  if (mesh.vertices.empty() || mesh.vertices.size() % 3 != 0)
    return MakeError(ErrorCode::kParseError,
                     "STL file '" + path + "': no complete triangles found");
  for (int i = 0; i + 2 < static_cast<int>(mesh.vertices.size()); i += 3)
    mesh.faces.emplace_back(i, i + 1, i + 2);
  return mesh;
}

// Binary or ASCII STL, unchecked.
Expected<TriangleMesh> ParseStl(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 84) {
    if (bytes.rfind("solid", 0) == 0) return ParseAsciiStl(bytes, path);
    return MakeError(ErrorCode::kParseError, "mesh file '" + path + "' is too short for STL");
  }
  uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  // A binary STL's size is fixed by its triangle count; anything else is ASCII or corrupt.
  if (bytes.size() != 84 + 50ull * n) {
    if (bytes.rfind("solid", 0) == 0) return ParseAsciiStl(bytes, path);
    return MakeError(ErrorCode::kParseError, "mesh file '" + path + "': binary STL of " +
                                                 std::to_string(n) + " triangles has wrong size");
  }
  TriangleMesh mesh;
  mesh.vertices.reserve(3 * n);
  for (uint32_t t = 0; t < n; ++t) {
    float data[12];
    std::memcpy(data, bytes.data() + 84 + 50ull * t, sizeof(data));
    for (int k = 0; k < 3; ++k)
      mesh.vertices.emplace_back(data[3 + 3 * k], data[4 + 3 * k], data[5 + 3 * k]);
    mesh.faces.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  return mesh;
}

}  // namespace

Status CheckMesh(const TriangleMesh& mesh, const std::string& path) {
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite())
      return MakeError(ErrorCode::kParseError, "mesh file '" + path + "': vertex " + std::to_string(i) + " is not finite");
    if (mesh.vertices[i].cwiseAbs().maxCoeff() > kMaxMeshCoordinateM)
      return MakeError(ErrorCode::kParseError, "mesh file '" + path + "': vertex " + std::to_string(i) + " lies over " +
                                                   std::to_string(static_cast<int>(kMaxMeshCoordinateM)) + " m out");
  }
  bool surface = false;
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const Eigen::Vector3i& f = mesh.faces[i];
    if (f.minCoeff() < 0 || f.maxCoeff() >= n)
      return MakeError(ErrorCode::kParseError, "mesh file '" + path + "': face " + std::to_string(i) +
                                                   " indexes a missing vertex (the mesh has " + std::to_string(n) + ")");
    const Eigen::Vector3f &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    surface = surface || (b - a).cross(c - a).norm() > 0;
  }
  if (mesh.faces.empty()) return MakeError(ErrorCode::kParseError, "mesh file '" + path + "' has no faces");
  if (!surface)
    return MakeError(ErrorCode::kParseError, "mesh file '" + path + "': all " + std::to_string(mesh.faces.size()) +
                                                 " faces have zero area");
  return Status::Ok();
}

Expected<TriangleMesh> DecodeStl(const std::string& bytes, const std::string& path) {
  Expected<TriangleMesh> mesh = ParseStl(bytes, path);
  if (!mesh.ok()) return mesh;
  if (Status s = CheckMesh(mesh.value(), path); !s.ok()) return s.error();
  return mesh;
}

Expected<TriangleMesh> ReadStl(const std::string& path) {
  auto file = ReadFileBytes(path, kMaxMeshFileBytes);
  if (!file.ok()) return MakeError(file.error().code, "mesh " + file.error().message);
  return DecodeStl(file.value(), path);
}


std::vector<SurfacePoint> SampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed) {
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0;
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    total += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                       .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]])
                       .norm();
    cumulative[i] = total;
  }
  std::vector<SurfacePoint> points;
  if (total <= 0 || count == 0) return points;
  std::mt19937_64 rng(seed);
  points.reserve(count);
  for (size_t s = 0; s < count; ++s) {
    const double pick = UnitFromBits(rng()) * total;
    const size_t i = std::min<size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        mesh.faces.size() - 1);
    const auto& f = mesh.faces[i];
    // Uniform barycentric sample by the square-root rule.
    const double r1 = std::sqrt(UnitFromBits(rng()));
    const double r2 = UnitFromBits(rng());
    const Eigen::Vector3f& a = mesh.vertices[f[0]];
    const Eigen::Vector3f& b = mesh.vertices[f[1]];
    const Eigen::Vector3f& c = mesh.vertices[f[2]];
    SurfacePoint p;
    p.position = static_cast<float>(1 - r1) * a + static_cast<float>(r1 * (1 - r2)) * b +
                 static_cast<float>(r1 * r2) * c;
    p.normal = (b - a).cross(c - a).normalized();
    points.push_back(p);
  }
  return points;
}

}  // namespace restock
