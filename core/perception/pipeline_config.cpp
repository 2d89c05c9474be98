#include "core/perception/pipeline_config.h"

#include "core/common/yaml_fields.h"

namespace restock {
namespace {

double Positive(const Field& f, const std::string& key, double fallback) {
  const double v = f.Get(key, fallback);
  if (!(v > 0)) f[key].Fail("must be > 0, got " + f[key].ValueText());
  return v;
}

int AtLeast(const Field& f, const std::string& key, int fallback, int lo) {
  const int v = f.Get(key, fallback);
  if (v < lo) f[key].Fail("must be >= " + std::to_string(lo) + ", got " + f[key].ValueText());
  return v;
}

Eigen::Vector3d Vec3Or(const Field& f, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!f.Has(key)) return fallback;
  return f[key].AsVec3();
}

}  // namespace

PipelineConfig LoadPipelineConfig(const std::string& path) {
  const Field root = Field::Load(path);
  root.RequireKeysIn({"pass_through", "plane", "cluster", "mls", "voxel", "fpfh", "opransac", "icp", "verify"});
  PipelineConfig c;
  if (root.Has("pass_through")) {
    const Field f = root["pass_through"];
    f.RequireKeysIn({"min", "max", "prefilter_leaf_m", "speckle_max_px", "speckle_jump_m", "veil_radius_px",
                     "veil_jump_m"});
    c.pass_through.prefilter_leaf_m = GetInRange(f, "prefilter_leaf_m", c.pass_through.prefilter_leaf_m, 0, 0.05);
    c.pass_through.speckle_max_px =
        static_cast<int>(GetInRange(f, "speckle_max_px", c.pass_through.speckle_max_px, 0, 10000));
    c.pass_through.speckle_jump_m = GetInRange(f, "speckle_jump_m", c.pass_through.speckle_jump_m, 1e-4, 1.0);
    c.pass_through.veil_radius_px = static_cast<int>(GetInRange(f, "veil_radius_px", c.pass_through.veil_radius_px, 0, 20));
    c.pass_through.veil_jump_m = GetInRange(f, "veil_jump_m", c.pass_through.veil_jump_m, 1e-4, 1.0);
    c.pass_through.min = Vec3Or(f, "min", c.pass_through.min);
    c.pass_through.max = Vec3Or(f, "max", c.pass_through.max);
    if ((c.pass_through.max - c.pass_through.min).minCoeff() <= 0)
      f.Fail("'max' must exceed 'min' on every axis");
  }
  if (root.Has("plane")) {
    const Field f = root["plane"];
    f.RequireKeysIn({"normal_k", "distance_threshold_m", "normal_distance_weight", "max_iterations",
                     "above_plane_m", "fit_leaf_m"});
    c.plane.normal_k = AtLeast(f, "normal_k", c.plane.normal_k, 3);
    c.plane.distance_threshold_m = Positive(f, "distance_threshold_m", c.plane.distance_threshold_m);
    c.plane.normal_distance_weight = GetInRange(f, "normal_distance_weight", c.plane.normal_distance_weight, 0, 1);
    c.plane.max_iterations = AtLeast(f, "max_iterations", c.plane.max_iterations, 1);
    c.plane.above_plane_m = Positive(f, "above_plane_m", c.plane.above_plane_m);
    c.plane.fit_leaf_m = GetInRange(f, "fit_leaf_m", c.plane.fit_leaf_m, 0, 0.1);
  }
  if (root.Has("cluster")) {
    const Field f = root["cluster"];
    f.RequireKeysIn({"tolerance_m", "min_points", "max_points"});
    c.cluster.tolerance_m = Positive(f, "tolerance_m", c.cluster.tolerance_m);
    c.cluster.min_points = AtLeast(f, "min_points", c.cluster.min_points, 1);
    c.cluster.max_points = AtLeast(f, "max_points", c.cluster.max_points, c.cluster.min_points);
  }
  if (root.Has("mls")) {
    const Field f = root["mls"];
    f.RequireKeysIn({"search_radius_m", "polynomial_order"});
    c.mls.search_radius_m = Positive(f, "search_radius_m", c.mls.search_radius_m);
    c.mls.polynomial_order = AtLeast(f, "polynomial_order", c.mls.polynomial_order, 0);
  }
  if (root.Has("voxel")) {
    const Field f = root["voxel"];
    f.RequireKeysIn({"leaf_m"});
    c.voxel.leaf_m = Positive(f, "leaf_m", c.voxel.leaf_m);
  }
  if (root.Has("fpfh")) {
    const Field f = root["fpfh"];
    f.RequireKeysIn({"normal_radius_m", "feature_radius_m"});
    c.fpfh.normal_radius_m = Positive(f, "normal_radius_m", c.fpfh.normal_radius_m);
    c.fpfh.feature_radius_m = Positive(f, "feature_radius_m", c.fpfh.feature_radius_m);
  }
  if (root.Has("opransac")) {
    const Field f = root["opransac"];
    f.RequireKeysIn({"max_iterations", "inlier_fraction", "num_samples", "similarity_threshold",
                     "inlier_distance_m", "gamma0", "gamma_steps", "delta_gamma", "fitness_threshold", "seed",
                     "patience", "bail_out_sample", "resting_starts", "resting_below_score",
                     "resting_height_tolerance_m"});
    auto& o = c.opransac;
    o.max_iterations = AtLeast(f, "max_iterations", o.max_iterations, 1);
    o.inlier_fraction = GetInRange(f, "inlier_fraction", o.inlier_fraction, 0, 1);
    o.num_samples = AtLeast(f, "num_samples", o.num_samples, 3);
    o.similarity_threshold = GetInRange(f, "similarity_threshold", o.similarity_threshold, 0, 1);
    o.inlier_distance_m = Positive(f, "inlier_distance_m", o.inlier_distance_m);
    o.gamma0 = AtLeast(f, "gamma0", o.gamma0, 1);
    o.gamma_steps = AtLeast(f, "gamma_steps", o.gamma_steps, 1);
    o.delta_gamma = AtLeast(f, "delta_gamma", o.delta_gamma, 0);
    o.fitness_threshold = GetInRange(f, "fitness_threshold", o.fitness_threshold, 0, 1);
    o.seed = static_cast<uint64_t>(AtLeast(f, "seed", static_cast<int>(o.seed), 0));
    o.patience = AtLeast(f, "patience", o.patience, 1);
    o.bail_out_sample = AtLeast(f, "bail_out_sample", o.bail_out_sample, 1);
    o.resting.enabled = f.Get("resting_starts", o.resting.enabled);
    o.resting.below_score = GetInRange(f, "resting_below_score", o.resting.below_score, 0, 1);
    o.resting.height_tolerance_m = Positive(f, "resting_height_tolerance_m", o.resting.height_tolerance_m);
  }
  if (root.Has("icp")) {
    const Field f = root["icp"];
    f.RequireKeysIn({"max_correspondence_m", "outlier_threshold_m", "max_iterations", "transformation_epsilon"});
    c.icp.max_correspondence_m = Positive(f, "max_correspondence_m", c.icp.max_correspondence_m);
    c.icp.outlier_threshold_m = Positive(f, "outlier_threshold_m", c.icp.outlier_threshold_m);
    c.icp.max_iterations = AtLeast(f, "max_iterations", c.icp.max_iterations, 1);
    c.icp.transformation_epsilon = Positive(f, "transformation_epsilon", c.icp.transformation_epsilon);
  }
  if (root.Has("verify")) {
    const Field f = root["verify"];
    f.RequireKeysIn({"candidates", "radius_m", "icp_iterations", "identity_check", "identity_tolerance", "refined_poses",
                       "rest_on_support"});
    c.verify.candidates = AtLeast(f, "candidates", c.verify.candidates, 0);
    c.verify.radius_m = Positive(f, "radius_m", c.verify.radius_m);
    c.verify.icp_iterations = AtLeast(f, "icp_iterations", c.verify.icp_iterations, 1);
    c.verify.identity_check = f.Get("identity_check", c.verify.identity_check);
    c.verify.identity_tolerance = GetInRange(f, "identity_tolerance", c.verify.identity_tolerance, 0.0, 1.0);
    c.verify.refined_poses = AtLeast(f, "refined_poses", c.verify.refined_poses, 1);
    c.verify.rest_on_support = f.Get("rest_on_support", c.verify.rest_on_support);
  }
  return c;
}

}  // namespace restock
