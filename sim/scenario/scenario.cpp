#include "sim/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "core/common/yaml_fields.h"
#include "core/geometry/camera.h"
#include "sim/scenario/domain_randomization.h"
#include "sim/scenario/faults.h"

namespace restock {
namespace {

// Defaults of the two cameras (docs/world.md explains the placement).
CameraConfig DefaultTrayCamera() {
  CameraConfig c;
  c.name = "tray";
  c.position = Vec3(1.02, 0.0, 0.12);
  c.look_at = Vec3(0.44, 0.0, -0.15);
  c.width = 1280;
  c.height = 720;
  c.fovy_deg = 58;  // D430-class module: 87 x 58 deg
  c.noise.subpixel_px = 0.08;
  c.noise.baseline_m = 0.050;
  c.noise.min_range_m = 0.16;
  c.noise.max_range_m = 3.0;
  return c;
}

CameraConfig DefaultWorkspaceCamera() {
  CameraConfig c;
  c.name = "workspace";
  c.position = Vec3(0.70, -1.90, 1.25);
  c.look_at = Vec3(0.05, 0.0, 0.05);
  c.width = 640;
  c.height = 480;
  c.fovy_deg = 43;  // Kinect v1: 57 x 43 deg
  c.noise.subpixel_px = 0.07;
  c.noise.baseline_m = 0.075;            // projector to IR camera
  c.noise.disparity_step_px = 1.0 / 8;   // Khoshelham and Elberink 2012
  c.noise.min_range_m = 0.5;
  c.noise.max_range_m = 4.5;
  return c;
}

void ReadNoise(const Field& f, DepthNoiseConfig& n) {
  f.RequireKeysIn({"enabled", "model", "subpixel_px", "baseline_m", "edge_jump_m", "dropout_fraction",
                   "min_range_m", "max_range_m", "angle_gain", "correlation_px", "correlated_fraction",
                   "disparity_step_px", "depth_unit_m", "veil_px", "flying_pixel_fraction",
                   "edge_invalid_fraction", "grazing_start_deg", "grazing_end_deg", "stereo_shadow",
                   "material_holes", "signal_reference_m", "dark_signal_full", "dark_signal_none",
                   "specular_lobe_deg"});
  n.enabled = f.Get("enabled", n.enabled);
  if (f.Has("model")) {
    const std::string model = f["model"].AsString();
    if (model == "stereo") n.model = DepthNoiseModel::kStereo;
    else if (model == "simple") n.model = DepthNoiseModel::kSimple;
    else f["model"].Fail("unknown depth noise model '" + model + "' (stereo | simple)");
  }
  n.subpixel_px = GetInRange(f, "subpixel_px", n.subpixel_px, 0.0, 2.0);
  n.baseline_m = GetInRange(f, "baseline_m", n.baseline_m, 0.005, 1.0);
  n.edge_jump_m = GetInRange(f, "edge_jump_m", n.edge_jump_m, 0.0, 10.0);
  n.dropout_fraction = GetInRange(f, "dropout_fraction", n.dropout_fraction, 0.0, 0.5);
  n.min_range_m = GetInRange(f, "min_range_m", n.min_range_m, 0.0, 10.0);
  n.max_range_m = GetInRange(f, "max_range_m", n.max_range_m, n.min_range_m + 0.01, 100.0);
  n.angle_gain = GetInRange(f, "angle_gain", n.angle_gain, 0.0, 10.0);
  n.correlation_px = GetInRange(f, "correlation_px", n.correlation_px, 0.0, 20.0);
  n.correlated_fraction = GetInRange(f, "correlated_fraction", n.correlated_fraction, 0.0, 1.0);
  n.disparity_step_px = GetInRange(f, "disparity_step_px", n.disparity_step_px, 0.0, 1.0);
  n.depth_unit_m = GetInRange(f, "depth_unit_m", n.depth_unit_m, 0.0, 0.01);
  n.veil_px = static_cast<int>(GetInRange(f, "veil_px", n.veil_px, 0, 10));
  n.flying_pixel_fraction = GetInRange(f, "flying_pixel_fraction", n.flying_pixel_fraction, 0.0, 1.0);
  n.edge_invalid_fraction = GetInRange(f, "edge_invalid_fraction", n.edge_invalid_fraction, 0.0, 1.0);
  if (n.flying_pixel_fraction + n.edge_invalid_fraction > 1)
    f.Fail("flying_pixel_fraction + edge_invalid_fraction exceed 1");
  n.grazing_start_deg = GetInRange(f, "grazing_start_deg", n.grazing_start_deg, 0.0, 90.0);
  n.grazing_end_deg = GetInRange(f, "grazing_end_deg", n.grazing_end_deg, n.grazing_start_deg, 90.0);
  n.stereo_shadow = f.Get("stereo_shadow", n.stereo_shadow);
  n.material_holes = f.Get("material_holes", n.material_holes);
  n.signal_reference_m = GetInRange(f, "signal_reference_m", n.signal_reference_m, 0.01, 100.0);
  n.dark_signal_full = GetInRange(f, "dark_signal_full", n.dark_signal_full, 0.0, 10.0);
  n.dark_signal_none = GetInRange(f, "dark_signal_none", n.dark_signal_none, n.dark_signal_full, 10.0);
  n.specular_lobe_deg = GetInRange(f, "specular_lobe_deg", n.specular_lobe_deg, 0.1, 90.0);
}

void ReadCamera(const Field& f, CameraConfig& c) {
  f.RequireKeysIn({"position", "look_at", "width", "height", "fovy_deg", "noise", "mounting_error"});
  if (f.Has("mounting_error")) {
    const Field e = f["mounting_error"];
    e.RequireKeysIn({"translation_m", "rotation_deg"});
    if (e.Has("translation_m")) c.mounting_error_m = e["translation_m"].AsVec3();
    if (e.Has("rotation_deg")) c.mounting_error_deg = e["rotation_deg"].AsVec3();
    if (c.mounting_error_m.norm() > 0.2 || c.mounting_error_deg.cwiseAbs().maxCoeff() > 20)
      e.Fail("a mounting error beyond 0.2 m or 20 deg is not a mounting error");
  }
  if (f.Has("position")) c.position = f["position"].AsVec3();
  if (f.Has("look_at")) c.look_at = f["look_at"].AsVec3();
  if ((c.position - c.look_at).norm() < 1e-3) f["look_at"].Fail("coincides with 'position'");
  if (f.Has("width")) c.width = static_cast<int>(CheckRange(f["width"], f["width"].AsInt(), 16, 1920));
  if (f.Has("height")) c.height = static_cast<int>(CheckRange(f["height"], f["height"].AsInt(), 16, 1080));
  c.fovy_deg = GetInRange(f, "fovy_deg", c.fovy_deg, 5.0, 150.0);
  if (f.Has("noise")) ReadNoise(f["noise"], c.noise);
}

void RequireLabel(const ProductCatalog& catalog, const Field& f) {
  const std::string label = f.AsString();
  if (catalog.Find(label)) return;
  std::string known;
  for (const auto& p : catalog.products) known += (known.empty() ? "" : ", ") + p.label;
  f.Fail("unknown product '" + label + "' in set " + std::to_string(catalog.set_id) +
         " (known: " + known + ")");
}

}  // namespace

const ProductSpec& SpecOf(const ProductPlacement& p, const std::vector<ProductCatalog>& catalogs) {
  for (const auto& c : catalogs)
    if (c.set_id == p.set_id)
      if (const ProductSpec* s = c.Find(p.label)) return *s;
  throw RestockError(MakeError(ErrorCode::kNotFound, "no product '" + p.label + "' in set " +
                                                         std::to_string(p.set_id)));
}

Scenario LoadScenario(const std::string& path, const std::string& assets_dir) {
  const Field root = Field::Load(path);
  root.RequireKeysIn({"name", "seed", "object_set", "tray", "shelf", "cameras", "proximity",
                      "physics", "robot", "randomization", "faults"});
  Scenario s;
  s.file = path;
  s.name = root.Get("name", std::string("unnamed"));
  const int seed = root["seed"].AsInt();
  if (seed < 0) root["seed"].Fail("must be >= 0, got " + root["seed"].ValueText());
  s.seed = static_cast<uint64_t>(seed);
  s.object_set = root["object_set"].AsInt();

  // Catalogs: the scenario's set, plus any set a distractor comes from.
  std::vector<ProductCatalog>& catalogs = s.catalogs;
  auto load_set = [&](int id, const Field& f) -> const ProductCatalog& {
    for (const auto& c : catalogs)
      if (c.set_id == id) return c;
    auto loaded = LoadCatalog(CatalogPath(assets_dir, id));
    if (!loaded.ok()) f.Fail("cannot load object set " + std::to_string(id) + ": " +
                             loaded.error().message);
    catalogs.push_back(std::move(loaded).value());
    return catalogs.back();
  };
  const ProductCatalog main_set = load_set(s.object_set, root["object_set"]);  // a copy: the vector grows

  const Field tray = root["tray"];
  tray.RequireKeysIn({"products", "count", "distractors", "duplicates", "min_distance_m", "margin_m",
                      "yaw_deg", "occlusion", "require_visible", "max_hidden_fraction", "deck_size_m",
                      "deck_near_x_m", "reach_check"});
  if (tray.Has("deck_size_m")) {
    const Field deck = tray["deck_size_m"];
    if (!deck.IsSequence() || deck.Size() != 2) deck.Fail("expected [length_x, width_y] in metres");
    s.deck_size_m = Eigen::Vector2d(CheckRange(deck.At(0), deck.At(0).AsDouble(), 0.3, 2.0),
                                    CheckRange(deck.At(1), deck.At(1).AsDouble(), 0.3, 2.0));
  }
  if (tray.Has("deck_near_x_m")) s.deck_near_x_m = GetInRange(tray, "deck_near_x_m", 0.3, 0.0, 2.0);
  s.reach_check = tray.Get("reach_check", s.reach_check);
  s.require_visible = tray.Get("require_visible", s.require_visible);
  s.max_hidden_fraction = GetInRange(tray, "max_hidden_fraction", s.max_hidden_fraction, 0.0, 1.0);
  std::set<std::string> names;
  auto add = [&](ProductPlacement p, const Field& f) {
    if (!names.insert(p.instance).second) f.Fail("product instance '" + p.instance +
                                                 "' appears twice");
    s.tray.push_back(std::move(p));
  };
  // `products` lists labels (placed at random) or {label, xy, yaw_deg} (placed there); or it is
  // `random`, and `count` distinct products are drawn from the set with the scenario's seed.
  const Field products = tray["products"];
  if (!products.IsSequence() && products.AsString() == "random") {
    // Drawn by PlaceProducts, so that --seed changes the products as well as their places.
    s.random_product_count = static_cast<int>(CheckRange(tray["count"], tray["count"].AsInt(), 1,
                                                         static_cast<double>(main_set.products.size())));
  } else {
    for (size_t i = 0; i < products.SizeAtMost(kMaxListedProducts); ++i) {
      const Field e = products.At(i);
      ProductPlacement p;
      const Field label_field = e.IsMap() ? e["label"] : e;
      if (e.IsMap()) e.RequireKeysIn({"label", "xy", "yaw_deg"});
      RequireLabel(main_set, label_field);
      p.label = p.instance = label_field.AsString();
      p.set_id = s.object_set;
      p.role = "tray";
      if (e.IsMap() && e.Has("xy")) {
        const auto xy = e["xy"].AsDoubles(2);
        p.fixed_xy = Eigen::Vector2d(xy[0], xy[1]);
        p.fixed_yaw_deg = e.Get("yaw_deg", 0.0);
      }
      add(std::move(p), e);
    }
  }
  if (tray.Has("duplicates")) {
    const Field dups = tray["duplicates"];
    for (size_t i = 0; i < dups.SizeAtMost(kMaxListedProducts); ++i) {
      const Field d = dups.At(i);
      d.RequireKeysIn({"label", "count"});
      RequireLabel(main_set, d["label"]);
      const int count = static_cast<int>(CheckRange(d["count"], d["count"].AsInt(), 1, 10));
      const std::string label = d["label"].AsString();
      for (int k = 0; k < count; ++k)
        add({label + "#" + std::to_string(k + 2), s.object_set, label, "duplicate", {}, {}, {}}, d);
    }
  }
  if (tray.Has("distractors")) {
    const Field ds = tray["distractors"];
    for (size_t i = 0; i < ds.SizeAtMost(kMaxListedProducts); ++i) {
      const Field d = ds.At(i);
      d.RequireKeysIn({"set", "label"});
      const int set_id = d["set"].AsInt();
      if (set_id == s.object_set) d["set"].Fail("a distractor must come from another object set");
      RequireLabel(load_set(set_id, d["set"]), d["label"]);
      const std::string label = d["label"].AsString();
      add({"distractor_" + label, set_id, label, "distractor", {}, {}, {}}, d);
    }
  }
  if (s.tray.empty() && s.random_product_count == 0) products.Fail("the tray needs at least one product");
  s.min_distance_m = CheckRange(tray, tray.Get("min_distance_m", s.min_distance_m), 0.0, 1.0);
  s.margin_m = CheckRange(tray, tray.Get("margin_m", s.margin_m), 0.0, 0.2);
  if (tray.Has("yaw_deg") && tray["yaw_deg"].AsString() != "random")
    s.fixed_yaw_deg = CheckRange(tray["yaw_deg"], tray["yaw_deg"].AsDouble(), -360, 360);
  if (tray.Has("occlusion")) {
    const Field o = tray["occlusion"];
    o.RequireKeysIn({"occluder", "target"});
    const std::string occluder = o["occluder"].AsString(), target = o["target"].AsString();
    if (!names.count(occluder)) o["occluder"].Fail("'" + occluder + "' is not a tray product");
    if (!names.count(target)) o["target"].Fail("'" + target + "' is not a tray product");
    if (occluder == target) o["target"].Fail("a product cannot occlude itself");
    s.occlusion = std::make_pair(occluder, target);
    for (auto& p : s.tray)
      if (p.instance == occluder) p.role = "occluder";
  }

  if (root.Has("shelf")) {
    const Field shelf = root["shelf"];
    for (size_t i = 0; i < shelf.SizeAtMost(kMaxListedProducts); ++i) {
      const Field e = shelf.At(i);
      e.RequireKeysIn({"board", "label", "y", "depth", "unmapped"});
      RequireLabel(main_set, e["label"]);
      const FixtureLayout layout;
      const int board = static_cast<int>(
          CheckRange(e["board"], e["board"].AsInt(), 0, layout.shelf_board_z.size() - 1));
      const double y = CheckRange(e["y"], e["y"].AsDouble(), -layout.shelf_width / 2 + 0.05,
                                  layout.shelf_width / 2 - 0.05);
      const double depth = CheckRange(e, e.Get("depth", 0.15), 0.05, layout.shelf_depth - 0.05);
      ProductPlacement p{"shelf_" + std::to_string(i), s.object_set, e["label"].AsString(),
                         "shelf", {}, {}, {}};
      p.X_BO = PoseFromXyzYaw(
          Vec3(layout.shelf_front_x - depth, y, layout.shelf_board_z[board]), 0.0);
      p.unmapped = e.Get("unmapped", false);
      s.shelf.push_back(p);
    }
  }

  s.cameras = {DefaultTrayCamera(), DefaultWorkspaceCamera()};
  if (root.Has("cameras")) {
    const Field cams = root["cameras"];
    cams.RequireKeysIn({"tray", "workspace"});
    if (cams.Has("tray")) ReadCamera(cams["tray"], s.cameras[0]);
    if (cams.Has("workspace")) ReadCamera(cams["workspace"], s.cameras[1]);
  }
  if (root.Has("proximity")) {
    const Field p = root["proximity"];
    p.RequireKeysIn({"max_range_m", "noise_std_m", "out_of_range_value_m"});
    s.proximity.max_range_m = CheckRange(p, p.Get("max_range_m", s.proximity.max_range_m), 0.01, 5.0);
    s.proximity.noise_std_m = CheckRange(p, p.Get("noise_std_m", s.proximity.noise_std_m), 0.0, 0.1);
    s.proximity.out_of_range_value_m =
        CheckRange(p, p.Get("out_of_range_value_m", s.proximity.max_range_m), 0.0, 10.0);
  } else {
    s.proximity.out_of_range_value_m = s.proximity.max_range_m;
  }
  if (root.Has("physics")) {
    const Field p = root["physics"];
    p.RequireKeysIn({"timestep_s", "sleep_products"});
    s.timestep_s = p.Get("timestep_s", s.timestep_s);
    s.sleep_products = p.Get("sleep_products", s.sleep_products);
    // A whole number of steps per 20 ms command period.
    if (s.timestep_s != 0.0005 && s.timestep_s != 0.001 && s.timestep_s != 0.002)
      p["timestep_s"].Fail("must be 0.0005, 0.001 or 0.002 (0.5, 1 or 2 ms physics), got " +
                           p["timestep_s"].ValueText());
  }
  if (root.Has("robot")) root["robot"].RequireKeysIn({"description", "initial_joints_deg"});
  if (root.Has("robot") && root["robot"].Has("description")) {
    // Relative to the scenario's own folder, like every other file a scenario names.
    const std::filesystem::path file =
        std::filesystem::path(path).parent_path() / root["robot"]["description"].AsString();
    if (!std::filesystem::is_regular_file(file))
      root["robot"]["description"].Fail("no robot description file '" + file.string() + "'");
    s.robot = LoadRobotDescription(file.string());
  } else {
    s.robot = LoadRobotDescription(DefaultRobotDescriptionFile());
  }
  s.initial_joints_rad = s.robot.ready_joints_rad;
  if (root.Has("robot")) {
    const Field r = root["robot"];
    if (r.Has("initial_joints_deg")) {
      const Field q = r["initial_joints_deg"];
      if (!q.IsSequence() || q.Size() != s.robot.dof())
        q.Fail("expected " + std::to_string(s.robot.dof()) + " joint angles, one per joint of " + s.robot.file);
      const auto deg = q.AsDoubles(s.robot.dof());
      for (size_t i = 0; i < deg.size(); ++i) s.initial_joints_rad[i] = deg[i] * M_PI / 180.0;
    }
  }
  if (root.Has("randomization")) s.randomization = ReadRandomization(root["randomization"]);
  if (root.Has("faults")) s.faults = ReadFaults(root["faults"], s.cameras);
  return s;
}

void OverrideSeed(Scenario& scenario, uint64_t seed) { scenario.seed = seed; }

uint64_t DrawSeed(const Scenario& s) {
  if (s.layout_draw < 0) ThrowInvalid(s.file + ": layout draw " + std::to_string(s.layout_draw) + " is negative");
  // Draw 0 keeps the seed, so a scene the check accepts first is the one the seed always gave.
  return s.layout_draw == 0 ? s.seed : s.seed ^ (0x9e3779b97f4a7c15ull * static_cast<uint64_t>(s.layout_draw));
}

Pose CameraFrameOffset(const Vec3& translation_m, const Vec3& rotation_deg) {
  const Vec3 r = rotation_deg * M_PI / 180.0;
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(r.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(r.x(), Vec3::UnitX())).toRotationMatrix();
  X.translation() = translation_m;
  return X;
}

Pose NominalCameraPose(const CameraConfig& c) {
  return LookAt(c.position, c.look_at) * CameraFrameOffset(c.mounting_error_m, c.mounting_error_deg);
}

namespace {


// True when a product standing at xy is wholly inside the camera's image (with a 2% border):
// the bounding cylinder of its footprint, sampled at 16 points on its bottom and top rims.
bool WhollyVisible(const CameraConfig& cam, const Eigen::Vector2d& xy, double base_z, double radius,
                   double height) {
  const Pose X_CB = LookAt(cam.position, cam.look_at).inverse();
  const CameraIntrinsics K = IntrinsicsFromFovy(cam.width, cam.height, cam.fovy_deg);
  const double border_u = 0.02 * K.width, border_v = 0.02 * K.height;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    for (double z : {base_z, base_z + height}) {
      const Vec3 p_C = X_CB * Vec3(xy.x() + radius * std::cos(a), xy.y() + radius * std::sin(a), z);
      if (p_C.z() <= 0) return false;
      const double u = K.fx * p_C.x() / p_C.z() + K.cx, v = K.fy * p_C.y() / p_C.z() + K.cy;
      if (u < border_u || u > K.width - border_u || v < border_v || v > K.height - border_v) return false;
    }
  }
  return true;
}

// True when the upright cylinder (xy, radius, [base_z, base_z + height]) cuts the segment a-b.
bool SegmentHitsCylinder(const Vec3& a, const Vec3& b, const Eigen::Vector2d& xy, double radius, double base_z,
                         double height) {
  // Horizontal distance to the axis is below the radius on t in [t0, t1] (a quadratic in t).
  const Eigen::Vector2d d = (b - a).head<2>(), f = a.head<2>() - xy;
  const double qa = d.squaredNorm(), qb = 2 * f.dot(d), qc = f.squaredNorm() - radius * radius;
  double t0 = 0, t1 = 1;
  if (qa < 1e-12) {
    if (qc > 0) return false;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return false;
    t0 = std::max(0.0, (-qb - std::sqrt(disc)) / (2 * qa));
    t1 = std::min(1.0, (-qb + std::sqrt(disc)) / (2 * qa));
    if (t0 > t1) return false;
  }
  // z is linear in t: the segment is inside the cylinder if its z range there meets the height.
  const double z0 = a.z() + t0 * (b.z() - a.z()), z1 = a.z() + t1 * (b.z() - a.z());
  return std::max(z0, z1) >= base_z && std::min(z0, z1) <= base_z + height;
}

// The camera-facing side of product i sampled as rays to the camera: points on its near half, at
// its base, middle and top. The fraction of them that the other products' bounding cylinders cut.
double HiddenFraction(const Vec3& camera, size_t i, const std::vector<size_t>& others,
                      const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& r,
                      const std::vector<double>& h, double base_z) {
  const Eigen::Vector2d towards = (camera.head<2>() - xy[i]).normalized();
  const double facing = std::atan2(towards.y(), towards.x());
  int hidden = 0, rays = 0;
  for (int k = -4; k <= 4; ++k) {
    const double a = facing + k * M_PI / 8;
    for (double z : {base_z + 0.01, base_z + 0.5 * h[i], base_z + h[i]}) {
      const Vec3 p(xy[i].x() + r[i] * std::cos(a), xy[i].y() + r[i] * std::sin(a), z);
      ++rays;
      for (size_t j : others)
        if (j != i && SegmentHitsCylinder(p, camera, xy[j], r[j], base_z, h[j])) { ++hidden; break; }
    }
  }
  return double(hidden) / rays;
}

}  // namespace

FixtureLayout LayoutFor(const Scenario& s, FixtureLayout layout) {
  if (!s.deck_size_m && !s.deck_near_x_m) return layout;
  // The edge by the robot stays unless the scenario moves it.
  const double near_x = s.deck_near_x_m ? *s.deck_near_x_m : layout.tray_centre.x() - layout.tray_length_x / 2;
  if (s.deck_size_m) {
    layout.tray_length_x = s.deck_size_m->x();
    layout.tray_width_y = s.deck_size_m->y();
  }
  layout.tray_centre.x() = near_x + layout.tray_length_x / 2;
  return layout;
}

void PlaceProducts(Scenario& s, const FixtureLayout& layout) {
  const std::vector<ProductCatalog>& catalogs = s.catalogs;
  if (s.random_product_count > 0) {
    // `products: random`: distinct labels of the object set, drawn with the seed, go first.
    std::vector<std::string> labels;
    for (const auto& c : catalogs)
      if (c.set_id == s.object_set)
        for (const auto& p : c.products) labels.push_back(p.label);
    std::mt19937_64 pick(s.seed ^ 0xa0761d6478bd642full);
    for (size_t i = labels.size() - 1; i > 0; --i)
      std::swap(labels[i], labels[static_cast<size_t>(UnitFromBits(pick()) * (i + 1))]);
    std::vector<ProductPlacement> drawn;
    for (int i = 0; i < s.random_product_count; ++i)
      drawn.push_back({labels[i], s.object_set, labels[i], "tray", {}, {}, {}});
    s.tray.insert(s.tray.begin(), drawn.begin(), drawn.end());
    s.random_product_count = 0;
  }
  // A redraw (layout_draw > 0) moves the products, not the labels drawn above.
  std::mt19937_64 rng(DrawSeed(s));
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * UnitFromBits(rng()); };
  const double half_x = layout.tray_length_x / 2, half_y = layout.tray_width_y / 2;
  const Vec3 c = layout.tray_centre;

  // Largest footprints first: they are the hardest to fit.
  std::vector<size_t> order;
  for (size_t i = 0; i < s.tray.size(); ++i)
    if (s.tray[i].role != "occluder") order.push_back(i);
  std::vector<double> radius(s.tray.size());
  std::vector<double> height(s.tray.size());
  for (size_t i = 0; i < s.tray.size(); ++i) {
    radius[i] = SpecOf(s.tray[i], catalogs).FootprintRadius();
    height[i] = SpecOf(s.tray[i], catalogs).bounds.max().z();
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return radius[a] > radius[b]; });

  constexpr int kRestarts = 200, kTriesPerProduct = 500;
  std::vector<Eigen::Vector2d> xy(s.tray.size());
  // Products with a position from the file stand first; the random ones keep away from them.
  std::vector<size_t> fixed;
  for (size_t i : order) {
    if (!s.tray[i].fixed_xy) continue;
    xy[i] = *s.tray[i].fixed_xy;
    const Eigen::Vector2d off = (xy[i] - c.head<2>()).cwiseAbs();
    if (off.x() > half_x - radius[i] || off.y() > half_y - radius[i])
      throw RestockError(MakeError(ErrorCode::kInvalidArgument,
          s.file + ": field 'tray.products': product '" + s.tray[i].instance + "' at xy (" +
          std::to_string(xy[i].x()) + ", " + std::to_string(xy[i].y()) + ") is not on the tray"));
    fixed.push_back(i);
  }
  // Index of the occluder and its target, when the file asks for one.
  std::optional<size_t> occ, tgt;
  if (s.occlusion)
    for (size_t i = 0; i < s.tray.size(); ++i) {
      if (s.tray[i].instance == s.occlusion->first) occ = i;
      if (s.tray[i].instance == s.occlusion->second) tgt = i;
    }
  // The occluder stands between the tray camera and its target, a hand's breadth closer; false
  // when that spot is off the tray or taken.
  auto place_occluder = [&]() {
    const Eigen::Vector2d towards = (s.cameras[0].position.head<2>() - xy[*tgt]).normalized();
    const Eigen::Vector2d p = xy[*tgt] + towards * (radius[*occ] + radius[*tgt] + 0.01);
    if (std::fabs(p.x() - c.x()) > half_x - radius[*occ] || std::fabs(p.y() - c.y()) > half_y - radius[*occ])
      return false;
    for (size_t j = 0; j < s.tray.size(); ++j)
      if (j != *occ && j != *tgt && (p - xy[j]).norm() < radius[*occ] + radius[j] + 0.01) return false;
    xy[*occ] = p;
    return true;
  };

  bool placed = false;
  for (int restart = 0; restart < kRestarts && !placed; ++restart) {
    placed = true;
    std::vector<size_t> done = fixed;
    for (size_t i : order) {
      if (s.tray[i].fixed_xy) continue;
      const double lim_x = half_x - s.margin_m - radius[i], lim_y = half_y - s.margin_m - radius[i];
      if (lim_x < 0 || lim_y < 0) {
        throw RestockError(MakeError(ErrorCode::kInvalidArgument,
            s.file + ": field 'tray.products': product '" + s.tray[i].label +
            "' (footprint radius " + std::to_string(radius[i]) + " m) does not fit on the tray"));
      }
      bool ok = false;
      for (int t = 0; t < kTriesPerProduct && !ok; ++t) {
        const Eigen::Vector2d cand(c.x() + uniform(-lim_x, lim_x), c.y() + uniform(-lim_y, lim_y));
        ok = !s.require_visible ||
             WhollyVisible(s.cameras[0], cand, layout.tray_top_z(), radius[i], height[i]);
        for (size_t j : done) {
          if (!ok) break;
          const double need = std::max(s.min_distance_m, radius[i] + radius[j] + 0.01);
          if ((cand - xy[j]).norm() < need) ok = false;
        }
        // Wholly in view also means no product hides more than max_hidden_fraction of another.
        if (ok && s.require_visible) {
          xy[i] = cand;
          std::vector<size_t> with_i = done;
          with_i.push_back(i);
          const Vec3& cam = s.cameras[0].position;
          for (size_t j : with_i)
            if (ok && HiddenFraction(cam, j, with_i, xy, radius, height, layout.tray_top_z()) > s.max_hidden_fraction)
              ok = false;
        }
        if (ok) xy[i] = cand;
      }
      if (!ok) { placed = false; break; }
      done.push_back(i);
    }
    if (placed && occ) placed = place_occluder();
  }
  if (!placed) {
    const std::string field = occ ? "tray.occlusion" : "tray.min_distance_m";
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
        s.file + ": field '" + field + "': cannot place " + std::to_string(s.tray.size()) +
        " products " + std::to_string(s.min_distance_m) + " m apart on the " +
        std::to_string(layout.tray_length_x) + " x " + std::to_string(layout.tray_width_y) +
        " m tray" + std::string(s.require_visible ? " inside the tray camera's view" : "") +
        (occ ? " with '" + s.occlusion->first + "' in front of '" + s.occlusion->second + "'" : "") +
        " (lower min_distance_m or the product count)"));
  }
  for (size_t i = 0; i < s.tray.size(); ++i) {
    const std::optional<double> yaw_deg = s.tray[i].fixed_yaw_deg ? s.tray[i].fixed_yaw_deg : s.fixed_yaw_deg;
    const double yaw = yaw_deg ? *yaw_deg * M_PI / 180.0 : uniform(-M_PI, M_PI);
    s.tray[i].X_BO = PoseFromXyzYaw(Vec3(xy[i].x(), xy[i].y(), layout.tray_top_z()), yaw);
  }
}

}  // namespace restock
