#include "core/catalog/product_catalog.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/common/yaml_fields.h"

namespace restock {

const char* ToString(Symmetry s) {
  switch (s) {
    case Symmetry::kBox: return "box";
    case Symmetry::kAxisymmetric: return "axisymmetric";
    case Symmetry::kNone: return "none";
  }
  return "?";
}

double ProductSpec::FootprintRadius() const {
  const Eigen::Vector3d lo = bounds.min(), hi = bounds.max();
  return std::hypot(std::max(std::fabs(lo.x()), std::fabs(hi.x())), std::max(std::fabs(lo.y()), std::fabs(hi.y())));
}

double ProductSpec::GraspWidth() const {
  const Eigen::Vector3d extent = bounds.sizes();
  return std::min(extent.x(), extent.y());
}

const ProductSpec* ProductCatalog::Find(const std::string& label) const {
  for (const auto& p : products)
    if (p.label == label) return &p;
  return nullptr;
}

std::string CatalogPath(const std::string& assets_dir, int set_id) {
  return (std::filesystem::path(assets_dir) / "products" / ("set" + std::to_string(set_id) + ".yaml"))
      .string();
}

namespace {

double Positive(const Field& f) {
  const double v = f.AsDouble();
  if (!(v > 0)) f.Fail("must be > 0, got " + f.ValueText());
  return v;
}

ShapePart ReadPart(const Field& f) {
  ShapePart part;
  const std::string type = f["type"].AsString();
  if (f.Has("pos")) part.pos = f["pos"].AsVec3();
  if (type == "box") {
    f.RequireKeysIn({"type", "pos", "size"});
    part.type = ShapePart::Type::kBox;
    part.size = f["size"].AsVec3();
    if (!(part.size.minCoeff() > 0)) f["size"].Fail("every extent must be > 0");
  } else if (type == "cylinder") {
    f.RequireKeysIn({"type", "pos", "radius", "height"});
    part.type = ShapePart::Type::kCylinder;
    part.radius = Positive(f["radius"]);
    part.height = Positive(f["height"]);
  } else if (type == "lathe") {
    f.RequireKeysIn({"type", "pos", "profile"});
    part.type = ShapePart::Type::kLathe;
    const Field prof = f["profile"];
    if (prof.Size() < 2) prof.Fail("a lathe profile needs at least 2 (r, z) points");
    for (size_t i = 0; i < prof.SizeAtMost(kMaxProfilePoints); ++i) {
      const auto rz = prof.At(i).AsDoubles(2);
      if (rz[0] < 0) prof.At(i).Fail("radius must be >= 0");
      part.profile.emplace_back(rz[0], rz[1]);
    }
  } else if (type == "handle") {
    f.RequireKeysIn({"type", "pos", "major_radius", "minor_radius"});
    part.type = ShapePart::Type::kHandle;
    part.major_radius = Positive(f["major_radius"]);
    part.minor_radius = Positive(f["minor_radius"]);
  } else {
    f["type"].Fail("unknown part type " + f["type"].ValueText() +
                   " (box, cylinder, lathe, handle)");
  }
  return part;
}

ProductSpec ReadProduct(const Field& f, const std::filesystem::path& dir, int set_id) {
  f.RequireKeysIn({"label", "name", "symmetry", "mass_kg", "friction", "surface", "parts", "grasp_frame"});
  ProductSpec p;
  p.label = f["label"].AsString();
  p.name = f.Get("name", p.label);
  const std::string sym = f["symmetry"].AsString();
  if (sym == "box") p.symmetry = Symmetry::kBox;
  else if (sym == "axisymmetric") p.symmetry = Symmetry::kAxisymmetric;
  else if (sym == "none") p.symmetry = Symmetry::kNone;
  else f["symmetry"].Fail("unknown symmetry " + f["symmetry"].ValueText() +
                          " (box, axisymmetric, none)");
  p.mass_kg = Positive(f["mass_kg"]);
  p.friction = CheckRange(f["friction"], f["friction"].AsDouble(), 0.05, 2.0);
  if (f.Has("surface")) {
    const Field s = f["surface"];
    s.RequireKeysIn({"albedo", "specular"});
    if (s.Has("albedo")) p.surface.albedo = CheckRange(s["albedo"], s["albedo"].AsDouble(), 0.0, 1.0);
    if (s.Has("specular")) p.surface.specular = CheckRange(s["specular"], s["specular"].AsDouble(), 0.0, 1.0);
  }
  const Field parts = f["parts"];
  if (parts.Size() == 0) parts.Fail("a product needs at least one part");
  for (size_t i = 0; i < parts.SizeAtMost(kMaxProductParts); ++i) p.parts.push_back(ReadPart(parts.At(i)));
  if (f.Has("grasp_frame")) {
    const Field g = f["grasp_frame"];
    g.RequireKeysIn({"pos", "yaw_deg"});
    p.X_OG = PoseFromXyzYaw(g["pos"].AsVec3(), g.Get("yaw_deg", 0.0) * M_PI / 180.0);
  } else if (p.symmetry == Symmetry::kNone) {
    f.Fail("product '" + p.label + "' has symmetry 'none' and so needs a 'grasp_frame'");
  }
  const TriangleMesh mesh = ProductMesh(p);
  for (const auto& v : mesh.vertices) p.bounds.extend(v.cast<double>());
  const std::filesystem::path set_dir = dir / ("set" + std::to_string(set_id));
  p.mesh_path = (set_dir / (p.label + ".stl")).string();
  p.pc_model_path = (set_dir / (p.label + ".pcd")).string();
  return p;
}

}  // namespace

Expected<ProductCatalog> LoadCatalog(const std::string& yaml_path) {
  try {
    const Field root = Field::Load(yaml_path);
    root.RequireKeysIn({"set", "description", "products"});
    ProductCatalog catalog;
    catalog.path = yaml_path;
    catalog.set_id = root["set"].AsInt();
    const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
    const Field products = root["products"];
    for (size_t i = 0; i < products.SizeAtMost(kMaxCatalogProducts); ++i) {
      ProductSpec p = ReadProduct(products.At(i), dir, catalog.set_id);
      if (catalog.Find(p.label))
        products.At(i)["label"].Fail("duplicate product label '" + p.label + "'");
      catalog.products.push_back(std::move(p));
    }
    if (catalog.products.empty()) products.Fail("the set has no products");
    return catalog;
  } catch (const RestockError& e) {
    return e.error();
  }
}

}  // namespace restock
