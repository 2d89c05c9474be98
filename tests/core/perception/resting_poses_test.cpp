#include "core/perception/resting_poses.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/catalog/product_catalog.h"
#include "core/catalog/product_symmetry.h"
#include "core/io/pcd_io.h"
#include "core/perception/features.h"
#include "tests/build_paths.h"

namespace restock {
namespace {

// A start must be near enough for the verification's 4 mm ICP to finish it: within the 7.5 mm
// inlier distance at the box's centre and 3 deg (the settle is one short ICP on one view).
constexpr double kStartCentreTol_m = 0.0075;
constexpr double kStartRotTol_deg = 3.0;

struct Catalogued {
  OrientedCloud model;
  const ProductSpec* spec = nullptr;
};

Catalogued FromSetTwo(const std::string& label) {
  static const auto catalog = LoadCatalog(CatalogPath(restock::testing::AssetsDir(), 2));
  Catalogued p;
  p.spec = catalog.value().Find(label);
  auto m = ReadPcModel(p.spec->pc_model_path);
  EXPECT_TRUE(m.ok());
  p.model = m.value();
  return p;
}

// The faces of the model at X that a camera at `eye` sees, normals estimated as the pipeline does.
OrientedCloud SeenFaces(const OrientedCloud& model, const Eigen::Isometry3f& X, const Eigen::Vector3f& eye) {
  OrientedCloud raw;
  for (size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3f p = X * model.points[i];
    if (SeenFrom(eye, p, X.linear() * model.normals[i]) && p.z() > 0.006f) raw.points.push_back(p);
  }
  auto described = PrepareForMatching(raw, PipelineConfig{}, eye);
  EXPECT_TRUE(described.ok());
  return described.value().cloud;
}

// How far a start is from the truth, its box's symmetries allowed: centre distance and angle.
std::pair<double, double> StartError(const Catalogued& p, const Eigen::Matrix4f& start, const Eigen::Isometry3f& truth) {
  const Eigen::Vector3f centre = p.spec->bounds.center().cast<float>();
  const Eigen::Isometry3f X(start);
  const double d = (X * centre - truth * centre).norm();
  double angle = Eigen::AngleAxisf(X.linear().transpose() * truth.linear()).angle();
  for (const Mat3& S : BoxSymmetries(p.spec->bounds.sizes()))
    angle = std::min<double>(angle, Eigen::AngleAxisf((X.linear() * S.cast<float>()).transpose() * truth.linear()).angle());
  return {d, angle * 180 / M_PI};
}

Viewpoint OnTheTray(const Eigen::Vector3f& eye) {
  Viewpoint view(eye);
  view.support_plane = Eigen::Vector4f(0, 0, 1, 0);
  return view;
}

// The muesli box F seen edge-on (its 5 cm face towards the camera, its wide face at 75 deg): the
// view OPRANSAC's triangles missed on the task bench's seeds 107, 108, 119 and 129. One start
// lands on it.
TEST(RestingPosesTest, ABoxSeenEdgeOnGetsAStartAtItsPose) {
  const Catalogued f = FromSetTwo("F");
  Eigen::Isometry3f truth = Eigen::Isometry3f::Identity();
  truth.linear() = Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  truth.translation() = Eigen::Vector3f(0.45f, -0.1f, 0.0f);
  // Along the box's own x axis (its narrow face's normal), turned 15 deg, from above.
  const Eigen::Vector3f x = truth.linear().col(0), y = truth.linear().col(1);
  const Eigen::Vector3f eye = truth.translation() + 0.55f * (std::cos(0.26f) * x + std::sin(0.26f) * y) +
                              Eigen::Vector3f(0, 0, 0.3f);
  const OrientedCloud cluster = SeenFaces(f.model, truth, eye);
  ASSERT_GT(cluster.size(), 200u);
  const auto starts = RestingPoseStarts(f.model, cluster, OnTheTray(eye), PipelineConfig{}.opransac.resting);
  ASSERT_FALSE(starts.empty());
  double best_d = 1e9, best_angle = 1e9;
  for (const auto& s : starts) {
    const auto [d, angle] = StartError(f, s, truth);
    if (d + angle / 100 < best_d + best_angle / 100) best_d = d, best_angle = angle;
  }
  EXPECT_LT(best_d, kStartCentreTol_m);
  EXPECT_LT(best_angle, kStartRotTol_deg);
}

// A cluster as tall as no face of the model (the pasta box E, 19 cm, against the 12 cm spice box
// I) gets no start: the model cannot stand there.
TEST(RestingPosesTest, AClusterOfAnotherHeightGetsNone) {
  const Catalogued e = FromSetTwo("E"), i = FromSetTwo("I");
  Eigen::Isometry3f truth = Eigen::Isometry3f::Identity();
  truth.translation() = Eigen::Vector3f(0.4f, 0.0f, 0.0f);
  const Eigen::Vector3f eye(1.0f, 0.1f, 0.4f);
  const OrientedCloud cluster = SeenFaces(e.model, truth, eye);
  const RestingStartsConfig config = PipelineConfig{}.opransac.resting;
  EXPECT_FALSE(RestingPoseStarts(e.model, cluster, OnTheTray(eye), config).empty());
  EXPECT_TRUE(RestingPoseStarts(i.model, cluster, OnTheTray(eye), config).empty());
}

// Without a support plane (a recorded cloud, say) or with the starts off, there are none.
TEST(RestingPosesTest, NoPlaneOrSwitchedOffGivesNone) {
  const Catalogued e = FromSetTwo("E");
  const Eigen::Vector3f eye(1.0f, 0.1f, 0.4f);
  const OrientedCloud cluster = SeenFaces(e.model, Eigen::Isometry3f::Identity(), eye);
  RestingStartsConfig config = PipelineConfig{}.opransac.resting;
  EXPECT_TRUE(RestingPoseStarts(e.model, cluster, Viewpoint(eye), config).empty());
  config.enabled = false;
  EXPECT_TRUE(RestingPoseStarts(e.model, cluster, OnTheTray(eye), config).empty());
}

// A pose floating or sunk off a tilted support is moved along its normal only, until the model's
// lowest point is on it: orientation and the position along the plane are kept.
TEST(RestOnSupportTest, SetsAPoseDownOnTheSupportAlongItsNormalOnly) {
  const Catalogued d = FromSetTwo("D");
  Viewpoint view(Eigen::Vector3f(1.3f, 0, 0.4f));
  const Eigen::Vector3f up = Eigen::AngleAxisf(0.03f, Eigen::Vector3f::UnitX()) * Eigen::Vector3f::UnitZ();
  view.support_plane = Eigen::Vector4f(up.x(), up.y(), up.z(), 0.02f);  // 2 cm below the origin
  for (const float gap : {0.025f, -0.01f}) {
    Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
    X.linear() = Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ()).toRotationMatrix() *
                 Eigen::AngleAxisf(0.05f, Eigen::Vector3f::UnitY()).toRotationMatrix();
    X.translation() = Eigen::Vector3f(0.6f, 0.1f, 0.0f);
    float lowest = 1e9f;
    for (const auto& p : d.model.points) lowest = std::min(lowest, up.dot(X * p) + 0.02f);
    X.translation() += (gap - lowest) * up;  // now `gap` above (or below) the support
    const Eigen::Matrix4f set = RestOnSupport(d.model, X.matrix(), view);
    float after = 1e9f;
    for (const auto& p : d.model.points)
      after = std::min(after, up.dot(set.topLeftCorner<3, 3>() * p + set.topRightCorner<3, 1>()) + 0.02f);
    EXPECT_NEAR(after, 0.0f, 1e-5f) << "gap " << gap;
    EXPECT_TRUE((set.topLeftCorner<3, 3>().isApprox(X.linear())));
    const Eigen::Vector3f moved = set.topRightCorner<3, 1>() - X.translation();
    EXPECT_NEAR(moved.dot(up), -gap, 1e-5f);
    EXPECT_NEAR((moved - moved.dot(up) * up).norm(), 0.0f, 1e-6f);
  }
  // Without a support plane nothing is moved.
  const Eigen::Matrix4f X = Eigen::Matrix4f::Identity();
  EXPECT_TRUE(RestOnSupport(d.model, X, Viewpoint(Eigen::Vector3f(1, 0, 0))).isApprox(X));
}

}  // namespace
}  // namespace restock
