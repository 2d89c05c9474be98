// Our own checked readers of the OBJ and PLY mesh formats: a hostile or broken file is
// an error naming the file, the line or element and what is wrong, never a crash. STL's reader is
// in core/geometry/mesh.* beside the mesh it fills.
#pragma once

#include <string>

#include "core/common/expected.h"
#include "core/geometry/mesh.h"

namespace restock {

/// The most vertices and triangles one OBJ or PLY mesh may have (ours: 20 and 10 million, 360 MB
/// decoded; a binary STL, bounded by kMaxMeshFileBytes, has at most 5.4 million triangles).
constexpr uint64_t kMaxMeshVertices = 20'000'000;
constexpr uint64_t kMaxMeshTriangles = 10'000'000;

/// Decodes Wavefront OBJ text from `bytes` (`path` names it in errors): `v x y z [w]` vertices and
/// `f` faces of 3 or more corners (`i`, `i/t`, `i//n`, `i/t/n`; a negative index counts back from
/// the latest vertex), fan-triangulated. Other statements (vn, vt, g, o, s, usemtl, l, ...) are
/// skipped. The mesh then passes CheckMesh. Errors name the line.
Expected<TriangleMesh> DecodeObj(const std::string& bytes, const std::string& path);

/// Decodes PLY 1.0 (ascii, binary_little_endian or binary_big_endian) from `bytes`: the `vertex`
/// element's scalar x, y, z and the `face` element's `vertex_indices` (or `vertex_index`) list,
/// fan-triangulated; every other element and property is read past. Every count is checked
/// against the bytes that remain before anything is allocated. The mesh then passes CheckMesh.
/// Errors name the header line, or the element and record.
Expected<TriangleMesh> DecodePly(const std::string& bytes, const std::string& path);

}  // namespace restock
