// Product sets: what each product is (shape parts, symmetry class, grasp frame, mass, friction) and
// where its CAD model (STL) and PC-model (PCD) live. Loaded once from assets/products/setN.yaml.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/mesh.h"
#include "core/geometry/pose.h"

namespace restock {

/// Resource limits of a catalog file (ours; the paper's sets have 10 products of 1-3 parts).
constexpr size_t kMaxCatalogProducts = 256;
constexpr size_t kMaxProductParts = 64;
constexpr size_t kMaxProfilePoints = 1024;  // a lathe part's (r, z) profile

/// The symmetry classes of the grasp planner (paper, section 3.2).
enum class Symmetry { kBox, kAxisymmetric, kNone };
const char* ToString(Symmetry s);

/// One primitive of a product's shape, in the product frame O (origin at the centre of the base on
/// the support plane, z up). `pos` is the centre of the part's base (handle: the loop's centre).
struct ShapePart {
  enum class Type { kBox, kCylinder, kLathe, kHandle };
  Type type = Type::kBox;
  Vec3 pos = Vec3::Zero();
  Vec3 size = Vec3::Zero();               // box: full extents x, y, z [m]
  double radius = 0, height = 0;          // cylinder [m]
  std::vector<Eigen::Vector2d> profile;   // lathe: (r, z) from bottom to top [m]
  double major_radius = 0, minor_radius = 0;  // handle: half torus protruding along +x [m]
};

/// How a product's surface returns a depth camera's near-infrared light (sim/sensors/depth_noise.h): the
/// diffuse reflectance, and the share of light reflected as by a mirror (metal, glass, glossy
/// film). Defaults: matte printed cardboard (ours).
struct SurfaceOptics {
  double albedo = 0.6;    // near-IR diffuse reflectance, 0..1
  double specular = 0.0;  // 0 (matte) .. 1 (mirror)
};

/// A product of a set, as the catalog file describes it.
struct ProductSpec {
  std::string label;     // "A".."K" or a set-1 name; unique within its set
  std::string name;      // human description
  Symmetry symmetry = Symmetry::kBox;
  double mass_kg = 0;
  double friction = 0;   // sliding coefficient against pads and boards
  SurfaceOptics surface;
  std::vector<ShapePart> parts;
  std::optional<Pose> X_OG;  // fixed grasp frame, required when symmetry is kNone
  std::string mesh_path;     // absolute path of the CAD model (STL)
  std::string pc_model_path; // absolute path of the PC-model (PCD)
  Eigen::AlignedBox3d bounds;  // of the shape, in O

  /// Smallest horizontal extent: what the gripper must span to take the product upright.
  double GraspWidth() const;
  /// Radius of the circle about the origin that holds the footprint whatever the yaw.
  double FootprintRadius() const;
};

/// A whole set as loaded from its file.
struct ProductCatalog {
  int set_id = 0;
  std::string path;  // the YAML it came from
  std::vector<ProductSpec> products;

  /// The product with this label, or nullptr.
  const ProductSpec* Find(const std::string& label) const;
};

/// Loads and validates a catalog file; every error names the file, the product and the field.
Expected<ProductCatalog> LoadCatalog(const std::string& yaml_path);

/// The catalog file of set `set_id` under the assets folder: <assets>/products/set<N>.yaml.
std::string CatalogPath(const std::string& assets_dir, int set_id);

/// The triangle mesh of one part and of a whole product (the generated CAD model).
TriangleMesh PartMesh(const ShapePart& part);
TriangleMesh ProductMesh(const ProductSpec& product);

}  // namespace restock
