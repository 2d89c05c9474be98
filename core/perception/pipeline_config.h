// Parameters of the eight pipeline stages (paper, section 2.3.3), with their defaults and where each
// comes from: "Table 7" (the paper's alignment settings), "2.3.3" (the paper's text) or "ours".
// Loaded from YAML once and validated; errors name the file and the field.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

namespace restock {

/// 1. PassThrough: keep points inside an axis-aligned box of the cloud's frame, then thin them on
/// a fine voxel grid ("a series of PCL filters", 2.3.3) so the later stages' cost is bounded.
struct PassThroughConfig {
  // ours: inside the tray's rim in the robot base frame, up to 0.45 m above the deck
  Eigen::Vector3d min{0.315, -0.435, -0.20};
  Eigen::Vector3d max{0.605, 0.435, 0.30};
  double prefilter_leaf_m = 0.003;  // ours: 0 keeps every point
  // Before deprojection, on the organized frame: regions of at most this many pixels whose
  // neighbours join within the jump are flying pixels and veils (ours; 0 keeps them).
  int speckle_max_px = 20;
  double speckle_jump_m = 0.015;
  // Then pixels more than veil_jump_m behind the nearest depth within veil_radius_px: veils and
  // flying pixels between an edge and the background (ours; radius 0 keeps them).
  int veil_radius_px = 2;
  double veil_jump_m = 0.03;
};

/// 2. Plane segmentation: normals from k neighbours, then a RANSAC normal-plane fit.
struct PlaneConfig {
  int normal_k = 50;                   // 2.3.3 / Figure 5: k = 50 gives a clean support plane
  double distance_threshold_m = 0.008;  // ours: 3 sigma of the tray camera's noise at 0.9 m
  double normal_distance_weight = 0.1;  // ours (PCL's usual value)
  int max_iterations = 1000;           // ours
  double above_plane_m = 0.006;        // ours: points closer to the plane are support, not product
  double fit_leaf_m = 0.006;           // ours: normals and RANSAC on this grid (0: every point);
                                       // every point is then classified by its distance
};

/// 3. Euclidean cluster extraction with the fixed distance threshold d_t.
struct ClusterConfig {
  double tolerance_m = 0.01;  // d_t, ours: twice the point spacing at 0.9 m
  int min_points = 300;       // ours: smaller blobs are noise or slivers
  int max_points = 400000;
};

/// 4. Moving Least Squares on clusters and PC-models.
struct MlsConfig {
  double search_radius_m = 0.012;  // ours
  int polynomial_order = 2;        // ours (PCL default)
};

/// 5. VoxelGrid to a common density for scene and model.
struct VoxelConfig {
  double leaf_m = 0.005;  // ours
};

/// 6. FPFH descriptors.
struct FpfhConfig {
  double normal_radius_m = 0.012;   // ours
  double feature_radius_m = 0.025;  // ours: 5 leaves, a product's corner region
};

/// `fast` only (ours, core/perception/resting_poses.h): poses of a product standing on the
/// support plane, tried beside OPRANSAC's triangles on every cluster.
struct RestingStartsConfig {
  bool enabled = true;
  // Ours: tried on a cluster only where the triangles' best pose scores below this. On the task
  // bench's tuning seeds the misses scored 0.34-0.60 there and the default scene's products
  // 0.92-0.99: a pose that good is kept as found.
  double below_score = 0.8;
  double height_tolerance_m = 0.015;  // ours: the cluster's top within this of the model's height
                                      // (5 sigma of the tray camera's depth noise at 0.9 m)
  double settle_distance_m = 0.02;    // ours: the settling ICP's correspondences (a start is off by
                                      // up to half a face's depth, about 2 cm on our products)
  int settle_iterations = 15;         // ours
};

/// 7. OPRANSAC (Algorithm 1) around SampleConsensusPrerejective.
struct OpransacConfig {
  int max_iterations = 50000;          // Table 7: ransac_max_iter
  double inlier_fraction = 0.25;       // Table 7: ransac_inlier_fraction
  int num_samples = 3;                 // Table 7: ransac_num_samples
  double similarity_threshold = 0.9;   // Table 7: ransac_similarity_thresh
  double inlier_distance_m = 0.0075;   // delta_th, ours: 1.5 voxel leaves
  int gamma0 = 5;                      // ours: the paper does not give gamma_0
  int gamma_steps = 5;                 // N, ours
  int delta_gamma = 5;                 // 2.3.3: delta_gamma = 5
  double fitness_threshold = 0.3;      // delta_fit, ours (the paper does not give it)
  uint64_t seed = 1;
  // `fast` only (ours): a (cluster, gamma) run stops after this many hypotheses without a better
  // one, and a hypothesis is first scored on this many model points (the full count only when
  // that sample can still beat the run's best). 500 / 200 at first; halved on the
  // paper-like set-2 tuning seeds 1-4 (docs/perception.md).
  int patience = 250;
  int bail_out_sample = 100;
  RestingStartsConfig resting;  // `fast` only (ours): YAML resting_starts, resting_below_score,
                                // resting_height_tolerance_m
};

/// 8. ICP refinement.
struct IcpConfig {
  double max_correspondence_m = 0.01;  // Table 7: icp_max_cor
  double outlier_threshold_m = 0.01;   // Table 7: icp_out_thresh
  int max_iterations = 50000;          // Table 7: icp_max_iter
  double transformation_epsilon = 1e-10;  // ours: PCL compares squared motion: stop below 10 um
  double fitness_epsilon_m2 = 1e-9;       // ours: or when the mean squared error changes less
};

/// Verification of the best candidates after OPRANSAC (ours; used by methods that ask for it).
struct VerifyConfig {
  int candidates = 5;          // ours: clusters refined with ICP and rescored, best coarse scores first
  double radius_m = 0.004;     // ours: a point is explained within 4 mm after ICP
  int icp_iterations = 80;     // ours: 30 left look-alikes' own poses 1-3 deg off (docs/perception.md)
  // Ours: the chosen cluster must look most like the target. Every other model is verified on it
  // too; the target is rejected when one scores above its own by more than this fraction (0: any
  // better rival; tuned on the easy scenes' seeds 1-10 and the paper-like set-2 seeds 1-4,
  // docs/perception.md). Without it an absent product is "found" on the cluster of whichever
  // present product it resembles most.
  bool identity_check = true;
  double identity_tolerance = 0.0;
  // Ours: a cluster's best coarse poses (of at most 6 kept) that are refined and scored, for the
  // target and for each rival in the identity check alike.
  int refined_poses = 6;
  // Ours: every refined pose is set down on the support plane before it is scored (products stand
  // on the tray; stacked stock would need this off). Look-alikes then differ by their heights.
  bool rest_on_support = true;
};

/// Every stage's parameters.
struct PipelineConfig {
  PassThroughConfig pass_through;
  PlaneConfig plane;
  ClusterConfig cluster;
  MlsConfig mls;
  VoxelConfig voxel;
  FpfhConfig fpfh;
  OpransacConfig opransac;
  IcpConfig icp;
  VerifyConfig verify;
};

/// Loads a YAML file whose sections are the stages (pass_through, plane, cluster, mls, voxel,
/// fpfh, opransac, icp); missing fields keep their defaults. Throws RestockError naming the field.
PipelineConfig LoadPipelineConfig(const std::string& path);

}  // namespace restock
