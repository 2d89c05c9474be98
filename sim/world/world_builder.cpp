#include "sim/world/world_builder.h"

#include "core/catalog/product_assets.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace restock {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(9);
  out << v;
  return out.str();
}

std::string Vec(const Vec3& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string Quat(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

// A stable pastel colour per product, so the same product looks the same in every picture.
std::string ColourOf(int set_id, const std::string& label) {
  const uint64_t h = PcModelSeed(set_id, label);  // FNV-1a: the same on every machine
  const double r = 0.35 + 0.55 * ((h & 0xff) / 255.0);
  const double g = 0.35 + 0.55 * (((h >> 8) & 0xff) / 255.0);
  const double b = 0.35 + 0.55 * (((h >> 16) & 0xff) / 255.0);
  return Num(r) + " " + Num(g) + " " + Num(b) + " 1";
}

std::string MeshAssetName(int set_id, const std::string& label) {
  return "mesh_set" + std::to_string(set_id) + "_" + label;
}

std::string HullAssetName(int set_id, const std::string& label, size_t part) {
  return "hull_set" + std::to_string(set_id) + "_" + label + "_" + std::to_string(part);
}

// MuJoCo 2.2.2 finds a single contact between a cylinder (or convex hull) and a box, so an
// upright can or bottle on a board rests on one point and drifts into a spin. Eight small spheres
// around the rim of its base give it the stable support a real rim has (sphere-box is exact).
constexpr int kRimFeet = 8;
constexpr double kFootRadius = 0.002;

void AppendRimFeet(std::ostringstream& x, const Vec3& base, double rim_radius, const std::string& common) {
  for (int k = 0; k < kRimFeet; ++k) {
    const double a = 2 * M_PI * k / kRimFeet, r = rim_radius - kFootRadius;
    x << "      <geom type=\"sphere\" size=\"" << Num(kFootRadius) << "\" pos=\""
      << Vec(base + Vec3(r * std::cos(a), r * std::sin(a), kFootRadius)) << "\" " << common << "/>\n";
  }
}

// Collision geoms of one part: primitives where exact, the convex hull of the part otherwise.
void AppendCollision(std::ostringstream& x, const ShapePart& part, const ProductSpec& spec,
                     const std::string& name, double friction_scale) {
  const std::string common = "group=\"3\" condim=\"3\" friction=\"" + Num(spec.friction * friction_scale) +
                             " 0.0005 0.00001\" rgba=\"1 0 0 0.3\"";
  const bool on_base = std::fabs(part.pos.z() - spec.bounds.min().z()) < 1e-6;
  switch (part.type) {
    case ShapePart::Type::kBox:
      x << "      <geom type=\"box\" size=\"" << Vec(part.size / 2) << "\" pos=\""
        << Vec(part.pos + Vec3(0, 0, part.size.z() / 2)) << "\" " << common << "/>\n";
      return;
    case ShapePart::Type::kCylinder:
      x << "      <geom type=\"cylinder\" size=\"" << Num(part.radius) << " " << Num(part.height / 2)
        << "\" pos=\"" << Vec(part.pos + Vec3(0, 0, part.height / 2)) << "\" " << common << "/>\n";
      if (on_base) AppendRimFeet(x, part.pos, part.radius, common);
      return;
    case ShapePart::Type::kLathe:
      x << "      <geom type=\"mesh\" mesh=\"" << name << "\" " << common << "/>\n";
      if (on_base && part.profile.front().y() == 0 && part.profile.front().x() > 2 * kFootRadius)
        AppendRimFeet(x, part.pos, part.profile.front().x(), common);
      return;
    case ShapePart::Type::kHandle:
      x << "      <geom type=\"mesh\" mesh=\"" << name << "\" " << common << "/>\n";
      return;
  }
}

// Inline vertex list of a part, for MuJoCo to take the convex hull of.
std::string HullAsset(const ShapePart& part, const std::string& name) {
  const TriangleMesh m = PartMesh(part);
  std::ostringstream v;
  for (const auto& p : m.vertices) v << Num(p.x()) << " " << Num(p.y()) << " " << Num(p.z()) << " ";
  return "    <mesh name=\"" + name + "\" vertex=\"" + v.str() + "\"/>\n";
}

void AppendProductBody(std::ostringstream& x, const ProductPlacement& p, const ProductSpec& spec) {
  const Pose& X = *p.X_BO;
  const Eigen::Vector3d size = spec.bounds.sizes();
  const Eigen::Vector3d com = spec.bounds.center() + Vec3(p.com_offset_m.x(), p.com_offset_m.y(), 0);
  // Inertia of a solid box of the bounding extents: a fair approximation for packaged goods.
  const double m = spec.mass_kg * p.mass_scale;
  const Vec3 I(m / 12 * (size.y() * size.y() + size.z() * size.z()),
               m / 12 * (size.x() * size.x() + size.z() * size.z()),
               m / 12 * (size.x() * size.x() + size.y() * size.y()));
  x << "    <body name=\"" << ProductBodyName(p.instance) << "\" pos=\"" << Vec(X.translation())
    << "\" quat=\"" << Quat(X) << "\">\n";
  x << "      <freejoint/>\n";
  x << "      <inertial pos=\"" << Vec(com) << "\" mass=\"" << Num(m) << "\" diaginertia=\""
    << Vec(I) << "\"/>\n";
  x << "      <geom type=\"mesh\" mesh=\"" << MeshAssetName(p.set_id, p.label)
    << "\" group=\"0\" contype=\"0\" conaffinity=\"0\" rgba=\"" << ColourOf(p.set_id, p.label) << "\"/>\n";
  for (size_t k = 0; k < spec.parts.size(); ++k)
    AppendCollision(x, spec.parts[k], spec, HullAssetName(p.set_id, p.label, k), p.friction_scale);
  x << "    </body>\n";
}

void AppendFixtures(std::ostringstream& x, const FixtureLayout& L) {
  // Robot pedestal from the floor up to the base frame.
  const double ped_h = -L.floor_z;
  x << "    <geom name=\"floor\" type=\"plane\" size=\"4 4 0.1\" pos=\"0 0 " << Num(L.floor_z)
    << "\" material=\"floor\"/>\n";
  x << "    <geom name=\"pedestal\" type=\"box\" size=\"0.2 0.2 " << Num(ped_h / 2) << "\" pos=\"0 0 "
    << Num(L.floor_z + ped_h / 2) << "\" rgba=\"0.35 0.35 0.38 1\"/>\n";
  // Tray: deck slab on a trolley frame, with a low rim.
  const Vec3 c = L.tray_centre;
  const double deck_t = 0.02, hx = L.tray_length_x / 2, hy = L.tray_width_y / 2;
  x << "    <geom name=\"tray_deck\" type=\"box\" size=\"" << Num(hx) << " " << Num(hy) << " "
    << Num(deck_t / 2) << "\" pos=\"" << Vec(c - Vec3(0, 0, deck_t / 2)) << "\" material=\"tray\"/>\n";
  const double rim_t = 0.01, rim_h = L.tray_rim_height;
  const Vec3 rim_z(0, 0, rim_h / 2);
  x << "    <geom name=\"tray_rim_far\" type=\"box\" size=\"" << Num(rim_t / 2) << " " << Num(hy)
    << " " << Num(rim_h / 2) << "\" pos=\"" << Vec(c + Vec3(hx - rim_t / 2, 0, 0) + rim_z)
    << "\" material=\"tray\"/>\n";
  x << "    <geom name=\"tray_rim_near\" type=\"box\" size=\"" << Num(rim_t / 2) << " " << Num(hy)
    << " " << Num(rim_h / 2) << "\" pos=\"" << Vec(c + Vec3(-hx + rim_t / 2, 0, 0) + rim_z)
    << "\" material=\"tray\"/>\n";
  x << "    <geom name=\"tray_rim_left\" type=\"box\" size=\"" << Num(hx) << " " << Num(rim_t / 2)
    << " " << Num(rim_h / 2) << "\" pos=\"" << Vec(c + Vec3(0, hy - rim_t / 2, 0) + rim_z)
    << "\" material=\"tray\"/>\n";
  x << "    <geom name=\"tray_rim_right\" type=\"box\" size=\"" << Num(hx) << " " << Num(rim_t / 2)
    << " " << Num(rim_h / 2) << "\" pos=\"" << Vec(c + Vec3(0, -hy + rim_t / 2, 0) + rim_z)
    << "\" material=\"tray\"/>\n";
  const double leg_h = c.z() - deck_t - L.floor_z;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      x << "    <geom type=\"cylinder\" size=\"0.015 " << Num(leg_h / 2) << "\" pos=\""
        << Vec(Vec3(c.x() + sx * (hx - 0.03), c.y() + sy * (hy - 0.03), L.floor_z + leg_h / 2))
        << "\" rgba=\"0.6 0.6 0.62 1\"/>\n";
  // Shelving unit: back panel, two uprights, boards; open towards +x (the robot).
  const double back_x = L.shelf_front_x - L.shelf_depth, mid_x = L.shelf_front_x - L.shelf_depth / 2;
  const double half_w = L.shelf_width / 2, top_z = L.floor_z + L.shelf_height;
  x << "    <geom name=\"shelf_back\" type=\"box\" size=\"0.01 " << Num(half_w) << " "
    << Num(L.shelf_height / 2) << "\" pos=\"" << Vec(Vec3(back_x - 0.01, 0, L.floor_z + L.shelf_height / 2))
    << "\" material=\"shelf\"/>\n";
  for (int sy : {-1, 1})
    x << "    <geom name=\"shelf_side_" << (sy > 0 ? "left" : "right") << "\" type=\"box\" size=\""
      << Num(L.shelf_depth / 2) << " 0.015 " << Num(L.shelf_height / 2) << "\" pos=\""
      << Vec(Vec3(mid_x, sy * (half_w + 0.015), L.floor_z + L.shelf_height / 2))
      << "\" material=\"shelf\"/>\n";
  for (size_t b = 0; b < L.shelf_board_z.size(); ++b)
    x << "    <geom name=\"shelf_board_" << b << "\" type=\"box\" size=\"" << Num(L.shelf_depth / 2)
      << " " << Num(half_w) << " " << Num(L.shelf_board_thickness / 2) << "\" pos=\""
      << Vec(Vec3(mid_x, 0, L.shelf_board_z[b] - L.shelf_board_thickness / 2))
      << "\" material=\"board\"/>\n";
  x << "    <geom name=\"shelf_top\" type=\"box\" size=\"" << Num(L.shelf_depth / 2) << " "
    << Num(half_w + 0.03) << " 0.01\" pos=\"" << Vec(Vec3(mid_x, 0, top_z)) << "\" material=\"shelf\"/>\n";
}

// MuJoCo cameras look along -z with +y up; ours are optical (+z forward, +y down). Each sits on
// a mocap mount, so that a knock (a fault) moves it in the state, not the model.
void AppendCamera(std::ostringstream& x, const CameraConfig& cam) {
  const Pose X = LookAt(cam.position, cam.look_at);
  const Vec3 xa = X.linear().col(0), ya = -X.linear().col(1);
  x << "    <body name=\"" << CameraMountName(cam.name) << "\" mocap=\"true\" pos=\"" << Vec(cam.position)
    << "\" xyaxes=\"" << Vec(xa) << " " << Vec(ya) << "\">\n";
  x << "      <camera name=\"" << cam.name << "\" fovy=\"" << Num(cam.fovy_deg) << "\"/>\n";
  x << "    </body>\n";
}

}  // namespace

std::string ProductBodyName(const std::string& instance) { return "product:" + instance; }

std::string CameraMountName(const std::string& camera) { return "mount:" + camera; }

std::string BuildWorldXml(const Scenario& s, const FixtureLayout& layout, const WorldPaths& paths,
                          const std::string& model_dir) {
  const std::filesystem::path base = std::filesystem::absolute(model_dir);
  auto rel = [&](const std::string& file) {
    return std::filesystem::relative(std::filesystem::absolute(file), base).string();
  };
  int off_w = 1280, off_h = 720;  // room for the debug views as well as the cameras
  for (const auto& c : s.cameras) {
    off_w = std::max(off_w, c.width);
    off_h = std::max(off_h, c.height);
  }
  std::ostringstream x;
  x << "<mujoco model=\"restock:" << s.name << "\">\n";
  x << "  <option timestep=\"" << Num(s.timestep_s)
    << "\" cone=\"elliptic\" impratio=\"10\" solver=\"Newton\" iterations=\"50\" noslip_iterations=\"30\" noslip_tolerance=\"1e-9\"/>\n";
  // Constraint rows: condim-6 pads and boxes standing on four corners; 2.2.2 allocates njmax^2.
  x << "  <size njmax=\"1000\" nconmax=\"250\"/>\n";
  x << "  <visual>\n    <global offwidth=\"" << off_w << "\" offheight=\"" << off_h << "\"/>\n"
    << "    <quality offsamples=\"0\" shadowsize=\"2048\"/>\n"
    << "    <map znear=\"0.01\" zfar=\"20\"/>\n  </visual>\n";
  x << "  <include file=\"" << rel(s.robot.mjcf) << "\"/>\n";

  x << "  <asset>\n";
  x << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" width=\"256\" height=\"256\" "
       "rgb1=\"0.82 0.82 0.8\" rgb2=\"0.72 0.72 0.7\"/>\n";
  x << "    <material name=\"floor\" texture=\"grid\" texrepeat=\"8 8\"/>\n";
  x << "    <material name=\"tray\" rgba=\"0.55 0.6 0.65 1\"/>\n";
  x << "    <material name=\"shelf\" rgba=\"0.85 0.85 0.82 1\"/>\n";
  x << "    <material name=\"board\" rgba=\"0.75 0.62 0.45 1\"/>\n";
  std::vector<std::string> declared;
  auto all = s.tray;
  all.insert(all.end(), s.shelf.begin(), s.shelf.end());
  for (const auto& p : all) {
    const ProductSpec& spec = SpecOf(p, s.catalogs);
    const std::string mesh = MeshAssetName(p.set_id, p.label);
    if (std::find(declared.begin(), declared.end(), mesh) == declared.end()) {
      if (!std::filesystem::exists(spec.mesh_path))
        throw RestockError(MakeError(ErrorCode::kNotFound,
            s.file + ": product '" + p.label + "' of set " + std::to_string(p.set_id) +
            ": mesh file '" + spec.mesh_path + "' is missing (run 'restock assets')"));
      x << "    <mesh name=\"" << mesh << "\" file=\"" << rel(spec.mesh_path) << "\"/>\n";
      declared.push_back(mesh);
      for (size_t k = 0; k < spec.parts.size(); ++k) {
        const auto type = spec.parts[k].type;
        if (type == ShapePart::Type::kLathe || type == ShapePart::Type::kHandle)
          x << HullAsset(spec.parts[k], HullAssetName(p.set_id, p.label, k));
      }
    }
  }
  x << "  </asset>\n";

  x << "  <worldbody>\n";
  const double top = 0.7 * s.drawn.lighting, fill = 0.35 * s.drawn.lighting;
  x << "    <light name=\"top\" pos=\"0.2 0 2.2\" dir=\"0 0 -1\" diffuse=\"" << Vec(Vec3::Constant(top))
    << "\" castshadow=\"true\"/>\n";
  x << "    <light name=\"fill\" pos=\"1.5 -1.5 1.5\" dir=\"-1 1 -1\" diffuse=\"" << Vec(Vec3::Constant(fill))
    << "\" castshadow=\"false\"/>\n";
  AppendFixtures(x, layout);
  for (const auto& cam : s.cameras) AppendCamera(x, cam);
  for (const auto& p : all) {
    if (!p.X_BO)
      throw RestockError(MakeError(ErrorCode::kInternal, "product '" + p.instance + "' has no pose"));
    AppendProductBody(x, p, SpecOf(p, s.catalogs));
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

}  // namespace restock
