// Triangle meshes: the products' "CAD models", their STL files, and the CAD to PC-model sampling
// step of the paper (section 2.2).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace restock {

/// An indexed triangle mesh in metres; faces wind counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> faces;

  void Append(const TriangleMesh& other);
  double SurfaceArea() const;
  Eigen::AlignedBox3f Bounds() const;
};

/// Writes binary STL. Errors name the path.
Status WriteStl(const TriangleMesh& mesh, const std::string& path);

/// Reads binary or ASCII STL (vertices are not merged), at most kMaxMeshFileBytes, and checks the
/// result (CheckMesh). Errors name the path and what is wrong.
Expected<TriangleMesh> ReadStl(const std::string& path);

/// The same from a file's bytes (`path` names it in errors): the fuzz target's entry.
Expected<TriangleMesh> DecodeStl(const std::string& bytes, const std::string& path);

/// The largest mesh file read (ours: 256 MB, over 5 million binary STL triangles).
constexpr uint64_t kMaxMeshFileBytes = 256ull << 20;

/// No mesh coordinate lies farther out (ours: 10 km; products are under 1 m, and within it every
/// float edge cross product stays finite).
constexpr float kMaxMeshCoordinateM = 1e4f;

/// Checks a mesh read from `path`: every vertex finite and within kMaxMeshCoordinateM, every
/// face's indices in range, and at least one face of positive area. Zero-area faces are kept (they carry no surface, so sampling
/// passes them by); non-manifold edges are allowed (sampling needs none). Errors name the path
/// and the first offending vertex or face.
Status CheckMesh(const TriangleMesh& mesh, const std::string& path);

/// A point on a surface with its outward unit normal.
struct SurfacePoint {
  Eigen::Vector3f position;
  Eigen::Vector3f normal;
};

/// Samples `count` points uniformly by area over the mesh surface (section 2.2, CAD to PC-model).
/// The same seed gives the same points on every machine (our own uniform draw, not <random>'s).
std::vector<SurfacePoint> SampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed);

/// Uniform double in [0, 1) from a 64-bit generator word, identical across standard libraries.
inline double UnitFromBits(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace restock
