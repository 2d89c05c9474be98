// Scenario files (scenes/*.yaml): which products lie where, how the cameras and sensors are set up,
// and the seed. Loading validates every field once; placement turns the file and its seed into
// concrete product poses, the same on every run.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/product_catalog.h"
#include "core/geometry/pose.h"
#include "sim/scenario/robot_description.h"

namespace restock {

/// The most entries a scenario's product lists (tray products, duplicates, distractors, shelf)
/// each hold (ours: a 2 m x 2 m deck holds fewer 5 cm products 0.3 m apart), checked before
/// anything is built, so a hostile scene fails fast instead of filling memory.
constexpr size_t kMaxListedProducts = 64;
/// The most faults a scenario injects (ours).
constexpr size_t kMaxFaults = 64;

/// Which depth-camera model turns the renderer's ideal depth into what the core receives.
enum class DepthNoiseModel {
  kStereo,  // range- and angle-dependent, correlated disparity noise, quantised; shadows, veils, holes
  kSimple,  // white axial noise; every depth edge invalid (the first depth model)
};

/// Depth noise of an active-stereo / structured-light camera (docs/world.md gives each term's
/// equation and source).
struct DepthNoiseConfig {
  bool enabled = true;
  DepthNoiseModel model = DepthNoiseModel::kStereo;
  double subpixel_px = 0.08;        // RMS disparity error head-on; RMS depth = z^2 * subpixel / (f * b)
  double baseline_m = 0.050;        // stereo (or projector-camera) baseline along the image's +x
  double min_range_m = 0.16;
  double max_range_m = 3.0;
  double dropout_fraction = 0.002;  // random invalid pixels
  double edge_jump_m = 0.02;        // neighbouring depths differing by more make a depth edge
  // Stereo model only.
  double angle_gain = 0.05;           // sigma_d(theta) = subpixel (1 + gain theta^2 / (pi/2 - theta)^2)
  double correlation_px = 2.0;        // std of the Gaussian kernel that correlates the disparity noise
  double correlated_fraction = 0.7;   // share of the disparity variance that is correlated
  double disparity_step_px = 1.0 / 32;  // disparity quantisation (0: none)
  double depth_unit_m = 0.001;        // depth output quantisation (0: none)
  int veil_px = 2;                    // pixels either side of a depth edge that may fly or vanish
  double flying_pixel_fraction = 0.2;  // of veil pixels, given a depth between the two surfaces
  double edge_invalid_fraction = 0.3;  // of veil pixels, invalid
  double grazing_start_deg = 70;      // holes: probability rises linearly from 0 here ...
  double grazing_end_deg = 85;        // ... to 1 here, by the angle between ray and surface normal
  bool stereo_shadow = true;          // invalid where the second imager (or projector) cannot see
  // Holes on dark and specular surfaces (stereo model), from each product's surface optics: the
  // diffuse return signal = albedo (1 - specular) (signal_reference / z)^2 ...
  bool material_holes = true;
  double signal_reference_m = 1.5;  // ... so that a matte default surface (albedo 0.6) keeps full signal to 3 m
  double dark_signal_full = 0.05;   // hole probability 1 at or below this signal, falling linearly ...
  double dark_signal_none = 0.15;   // ... to 0 here
  double specular_lobe_deg = 10;    // mirror glare: holes with probability specular exp(-theta^2 / (2 lobe^2))
};

/// A depth camera mounted in the scene.
struct CameraConfig {
  std::string name;
  Vec3 position = Vec3::Zero();  // in the robot base frame [m]
  Vec3 look_at = Vec3::Zero();
  int width = 640, height = 480;
  double fovy_deg = 43;
  DepthNoiseConfig noise;
  // How far the installer's mounting pose (what the robot is told) is off the true one: applied in
  // the camera frame, so calibration has something to find. Zero by default.
  Vec3 mounting_error_m = Vec3::Zero();
  Vec3 mounting_error_deg = Vec3::Zero();  // rotations about the camera's x, y, z
};

/// A camera's small move in its own frame: rotations about its z, y, x (in that order) [deg],
/// then the translation [m]. A mounting error and a knock are both given so.
Pose CameraFrameOffset(const Vec3& translation_m, const Vec3& rotation_deg);

/// The pose the robot is told for a camera: the true one with the mounting error applied.
Pose NominalCameraPose(const CameraConfig& camera);

/// The gripper's proximity sensors.
struct ProximityConfig {
  double max_range_m = 0.30;
  double noise_std_m = 0.0;
  double out_of_range_value_m = 0.30;  // what a reading beyond max_range reports
};

/// A uniform range drawn once per run; lo == hi fixes the value.
struct Range {
  double lo = 0, hi = 0;
};

/// Domain randomisation (`randomization:` in a scenario): each value is drawn per run
/// from the scenario's seed and recorded in result.json. The defaults draw nothing.
struct RandomizationConfig {
  Range mass_scale{1, 1};               // every product's mass times this
  Range friction_scale{1, 1};           // every product's sliding friction times this
  double com_offset_m = 0;              // every product's centre of mass moved up to this on x and y
  Range pad_friction{0, 0};             // the pads' sliding friction (0 0: the model's)
  Range depth_noise_scale{1, 1};        // every camera's stereo matching error times this
  double camera_translation_m = 0;      // the tray camera's mount off what the robot is told, up to
  double camera_rotation_deg = 0;       // this per axis, on top of the file's mounting error
  Range lighting{1, 1};                 // ambient light: scales the scene lights and, as ambient infrared
                                        // washes out the projector's pattern, the depth dropout
  double initial_joint_offset_deg = 0;  // every arm joint's start off the file's, up to this
  double stock_offset_m = 0;            // every shelf product's y off the file's, up to this
  bool any() const;
};

/// What one run drew from RandomizationConfig: the values themselves, for result.json.
struct RandomizationDraw {
  bool applied = false;
  struct Product {
    std::string instance;
    double mass_scale = 1, friction_scale = 1;
    Eigen::Vector2d com_offset_m{0, 0};
  };
  std::vector<Product> products;        // tray and shelf, in the world's order
  double pad_friction = 0;              // 0: the model's
  double depth_noise_scale = 1;
  Vec3 camera_translation_m = Vec3::Zero(), camera_rotation_deg = Vec3::Zero();
  double lighting = 1;
  std::vector<double> initial_joint_offset_deg;
  std::vector<double> stock_offset_m;   // per shelf product
};

/// A fault injected into a run (`faults:` in a scenario), in the turn of `target` at
/// `after_s` into `phase` (or a time drawn from the seed within the phase).
struct FaultSpec {
  enum class Kind { kProximityDead, kProximityStuck, kDepthDropout, kCameraKnock, kLinkLost, kPull };
  Kind kind = Kind::kLinkLost;
  std::string target;               // tray label; empty: the run's first target
  std::string phase = "perceive";   // perceive, or an executed phase: pre-grasp, grasp,
                                    // manipulation, release, retreat
  std::optional<double> after_s;    // into the phase; empty: uniform over the planned phase
  int sensor = 1;                   // proximity faults: prox1..prox4
  double stuck_value_m = 0.05;      // what a stuck sensor keeps reading
  std::string camera = "tray";      // depth faults
  int regions = 4;                  // dropped rectangles per frame, at random places
  int region_size_px = 160;         // their side
  std::optional<std::array<int, 4>> region_px;  // or one given rectangle: u0, v0, u1, v1
  Vec3 knock_translation_m = Vec3::Zero();      // the camera's move in its own frame
  Vec3 knock_rotation_deg = Vec3::Zero();       // rotations about its x, y, z
  Vec3 pull_force_n = Vec3::Zero();             // on the target product, base frame
  std::string pull_product;                     // or on this other product instance (a neighbour
                                                // knocked, a shopper's hand); empty: the target
  double pull_duration_s = 0.5;
};
const char* ToString(FaultSpec::Kind kind);

/// A product to put somewhere specific, or to be placed at random when `pose` is empty.
struct ProductPlacement {
  std::string instance;          // unique body name, e.g. "F", "F#2", "distractor_glass"
  int set_id = 0;                // catalog the product comes from
  std::string label;
  std::string role;              // "tray", "distractor", "duplicate", "occluder", "shelf"
  std::optional<Pose> X_BO;      // resolved by PlaceProducts
  std::optional<Eigen::Vector2d> fixed_xy;  // tray position asked for in the file [m, base frame]
  std::optional<double> fixed_yaw_deg;      // and its yaw
  bool unmapped = false;         // shelf stock the workspace camera misses: left out of the map
  // Physics off the catalog's (domain randomisation; the robot still knows only the catalog's).
  double mass_scale = 1, friction_scale = 1;
  Eigen::Vector2d com_offset_m{0, 0};
};

/// A parsed, validated scenario; placement not yet applied.
struct Scenario {
  std::string file;              // the YAML it came from
  std::string name;
  uint64_t seed = 0;
  int object_set = 2;
  std::vector<ProductPlacement> tray;      // tray products, distractors and duplicates
  int random_product_count = 0;            // `products: random`: drawn by PlaceProducts
  std::vector<ProductPlacement> shelf;     // products already stocked on the shelf boards
  double min_distance_m = 0.30;            // between product centres on the tray (paper 2.3.4)
  double margin_m = 0.02;                  // products stay this far inside the tray's rim
  std::optional<double> fixed_yaw_deg;     // otherwise uniform yaw
  bool require_visible = true;             // tray products wholly inside the tray camera's image
  double max_hidden_fraction = 0;          // of a product's camera-facing side others may hide
  std::optional<Eigen::Vector2d> deck_size_m;  // another trolley deck [x, y]; its robot-side edge stays
  std::optional<double> deck_near_x_m;     // the deck's robot-side edge moved [m, base frame]
  bool reach_check = true;                 // every draw checked against the arm's reach (sim/task/scene_draw.h)
  int layout_draw = 0;                     // which draw of the scene the seed gives (0: the first; DrawSeed)
  std::vector<std::string> rejected_draws; // why each draw before it was rejected (sim/task/scene_draw.h)
  std::optional<std::pair<std::string, std::string>> occlusion;  // (occluder, target) instances
  std::vector<CameraConfig> cameras;
  ProximityConfig proximity;
  double timestep_s = 0.001;
  bool sleep_products = true;              // products at rest leave collision detection (sim/world/product_sleep.h)
  RobotDescription robot;                  // `robot.description`, or scenes/robot/sia5f.yaml
  std::vector<double> initial_joints_rad;  // arm start configuration, one per robot.joints
  std::vector<ProductCatalog> catalogs;    // the object set and any set distractors come from
  RandomizationConfig randomization;       // drawn per run when the world is built
  RandomizationDraw drawn;                 // what was drawn (ApplyRandomization)
  std::vector<FaultSpec> faults;           // injected by the task run
};

/// Loads and validates a scenario against the catalogs under `assets_dir`. A malformed file, an
/// unknown product or an out-of-range value throws RestockError naming file, field and value.
Scenario LoadScenario(const std::string& path, const std::string& assets_dir);

/// Replaces the scenario's seed (the --seed option).
void OverrideSeed(Scenario& scenario, uint64_t seed);

/// The seed of the scenario's draw `layout_draw`: the seed itself for the first draw, mixed with the
/// draw's index after it. A redraw draws the whole scene again: the tray's places and the domain
/// randomisation (the stock's places along the board are one of its values).
uint64_t DrawSeed(const Scenario& scenario);

/// The fixed supermarket fixtures, in the robot base frame (docs/world.md).
struct FixtureLayout {
  double floor_z = -0.60;
  // Tray (a trolley deck): axis-aligned, top surface at tray_top_z.
  // 0.32 x 0.90 m from x = 0.30 m: every spot within the arm's reach at some yaw, 10 cm clear of
  // the pedestal (docs/world.md, "Reach").
  Vec3 tray_centre{0.46, 0.0, -0.15};
  double tray_length_x = 0.32, tray_width_y = 0.90, tray_rim_height = 0.03;
  // Shelving unit behind the robot, open towards +x.
  double shelf_front_x = -0.45, shelf_depth = 0.40, shelf_width = 1.00;
  std::vector<double> shelf_board_z{-0.45, -0.05, 0.35, 0.75};  // board top surfaces
  double shelf_board_thickness = 0.02, shelf_height = 1.40;
  double tray_top_z() const { return tray_centre.z(); }
};

/// The layout with the scenario's deck size, when it asks for one.
FixtureLayout LayoutFor(const Scenario& scenario, FixtureLayout layout = {});

/// Resolves every placement's pose: random tray positions with the minimum distance, the optional
/// occluder in front of its target, shelf products on their boards. Throws RestockError when the
/// products cannot fit (naming the field and the numbers), never loops forever.
void PlaceProducts(Scenario& scenario, const FixtureLayout& layout);

/// The catalog entry of a placement.
const ProductSpec& SpecOf(const ProductPlacement& p, const std::vector<ProductCatalog>& catalogs);

}  // namespace restock
