// Meshes of the shape primitives: boxes, lathes (cylinders, bottles, cups, basins) and handles.
#include <cmath>

#include "core/catalog/product_catalog.h"

namespace restock {
namespace {

constexpr int kSegments = 48;  // around every revolved surface: < 0.3 mm chord error at r = 50 mm

TriangleMesh BoxMesh(const Vec3& base_centre, const Vec3& size) {
  TriangleMesh m;
  const Eigen::Vector3f lo = (base_centre - Vec3(size.x() / 2, size.y() / 2, 0)).cast<float>();
  const Eigen::Vector3f s = size.cast<float>();
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(lo.x() + ((i & 1) ? s.x() : 0), lo.y() + ((i & 2) ? s.y() : 0),
                            lo.z() + ((i & 4) ? s.z() : 0));
  // Two outward triangles per face, vertex bits (x, y, z).
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.emplace_back(q[0], q[1], q[2]);
    m.faces.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

// Revolves an (r, z) profile about z; ends with r > 0 are closed by flat caps.
TriangleMesh LatheMesh(const Vec3& base, const std::vector<Eigen::Vector2d>& profile) {
  TriangleMesh m;
  const int rings = static_cast<int>(profile.size());
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      const double t = 2 * M_PI * j / kSegments;
      m.vertices.emplace_back(base.x() + profile[i].x() * std::cos(t),
                              base.y() + profile[i].x() * std::sin(t), base.z() + profile[i].y());
    }
  }
  auto at = [](int i, int j) { return i * kSegments + (j % kSegments); };
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      m.faces.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      m.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  auto cap = [&](int ring, bool up) {
    if (profile[ring].x() <= 0) return;
    const int c = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(base.x(), base.y(), base.z() + profile[ring].y());
    for (int j = 0; j < kSegments; ++j) {
      if (up) m.faces.emplace_back(c, at(ring, j), at(ring, j + 1));
      else m.faces.emplace_back(c, at(ring, j + 1), at(ring, j));
    }
  };
  cap(0, false);
  cap(rings - 1, true);
  return m;
}

// Half a torus in the xz plane protruding along +x: the handle of a jug or detergent bottle.
TriangleMesh HandleMesh(const Vec3& centre, double R, double r) {
  TriangleMesh m;
  constexpr int kAlong = 24;
  for (int i = 0; i <= kAlong; ++i) {
    const double u = -M_PI / 2 + M_PI * i / kAlong;
    for (int j = 0; j < kSegments; ++j) {
      const double v = 2 * M_PI * j / kSegments;
      const double rho = R + r * std::cos(v);
      m.vertices.emplace_back(centre.x() + rho * std::cos(u), centre.y() + r * std::sin(v),
                              centre.z() + rho * std::sin(u));
    }
  }
  auto at = [](int i, int j) { return i * kSegments + (j % kSegments); };
  for (int i = 0; i < kAlong; ++i) {
    for (int j = 0; j < kSegments; ++j) {  // order chosen so normals point out of the tube
      m.faces.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      m.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  return m;
}

}  // namespace

TriangleMesh PartMesh(const ShapePart& part) {
  switch (part.type) {
    case ShapePart::Type::kBox: return BoxMesh(part.pos, part.size);
    case ShapePart::Type::kCylinder:
      return LatheMesh(part.pos, {{part.radius, 0.0}, {part.radius, part.height}});
    case ShapePart::Type::kLathe: return LatheMesh(part.pos, part.profile);
    case ShapePart::Type::kHandle: return HandleMesh(part.pos, part.major_radius, part.minor_radius);
  }
  return {};
}

TriangleMesh ProductMesh(const ProductSpec& product) {
  TriangleMesh mesh;
  for (const auto& part : product.parts) mesh.Append(PartMesh(part));
  return mesh;
}

}  // namespace restock
