#include "core/perception/baselines.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/catalog/product_catalog.h"
#include "core/io/pcd_io.h"
#include "core/perception/features.h"
#include "tests/build_paths.h"

namespace restock {
namespace {


OrientedCloud Model(const std::string& label) {
  auto catalog = LoadCatalog(CatalogPath(restock::testing::AssetsDir(), 1));
  auto m = ReadPcModel(catalog.value().Find(label)->pc_model_path);
  EXPECT_TRUE(m.ok());
  return m.value();
}

// The surface of `model` at X that a camera at `eye` sees (no noise, nothing in front).
OrientedCloud Seen(const OrientedCloud& model, const Eigen::Isometry3f& X, const Eigen::Vector3f& eye) {
  OrientedCloud out;
  for (size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3f p = X * model.points[i], n = X.linear() * model.normals[i];
    if (SeenFrom(eye, p, n)) out.points.push_back(p);
  }
  return out;
}

// A simple scene: the spray bottle (no symmetry) and the large box side by side, seen from one
// camera; each baseline must find the bottle on its own cluster and its pose within what an
// unoccluded noiseless view allows (5 mm, 5 deg after ICP), and the box on the other cluster.
// One test per baseline, so that ctest runs them side by side.
struct SimpleScene {
  PipelineConfig config;
  Eigen::Vector3f eye{1.1f, 0.0f, 0.35f};
  ModelLibrary models;
  std::vector<std::string> labels = {"spray_bottle", "large_box"};
  std::vector<Eigen::Isometry3f> poses = std::vector<Eigen::Isometry3f>(2, Eigen::Isometry3f::Identity());
  SceneSegmentation scene;
};

SimpleScene MakeSimpleScene() {
  SimpleScene s;
  s.poses[0].linear() = Eigen::AngleAxisf(-0.6f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  s.poses[0].translation() = Eigen::Vector3f(0.45f, -0.15f, 0.0f);
  s.poses[1].linear() = Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  s.poses[1].translation() = Eigen::Vector3f(0.5f, 0.2f, 0.0f);
  s.scene.view = Viewpoint(s.eye);
  for (size_t k = 0; k < s.labels.size(); ++k) {
    const OrientedCloud model = Model(s.labels[k]);
    EXPECT_TRUE(s.models.Add(s.labels[k], model, s.config).ok());
    const OrientedCloud seen = Seen(model, s.poses[k], s.eye);
    s.scene.clusters.push_back(seen.points);
    auto described = PrepareForMatching(seen, s.config, s.eye);
    EXPECT_TRUE(described.ok()) << described.error().message;
    if (described.ok()) s.scene.described.push_back(std::move(described).value());
  }
  return s;
}

// Each product's recognition by one baseline, checked as above.
void ExpectEachFound(const SimpleScene& s, const std::string& method,
                     const std::function<Expected<Recognition>(const std::string&)>& recognize) {
  for (size_t k = 0; k < s.labels.size(); ++k) {
    auto r = recognize(s.labels[k]);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r.value().recognized) << method << " " << s.labels[k];
    EXPECT_EQ(r.value().cluster, static_cast<int>(k)) << method << " " << s.labels[k];
    if (k != 0 || r.value().cluster != 0) continue;  // the box's pose is ambiguous by its symmetry
    const Eigen::Matrix4f X = r.value().X_BO;
    EXPECT_LT((X.block<3, 1>(0, 3) - s.poses[0].translation()).norm(), 0.005) << method;
    EXPECT_LT(Eigen::AngleAxisf(X.block<3, 3>(0, 0).transpose() * s.poses[0].linear()).angle() * 180 / M_PI, 5.0)
        << method;
  }
}

TEST(BaselinesTest, VfhFindsEachProductOfASimpleSceneAndItsPose) {
  const SimpleScene s = MakeSimpleScene();
  ASSERT_EQ(s.scene.described.size(), s.labels.size());
  auto views = VfhLibrary::Build(s.models, VfhConfig{});
  ASSERT_TRUE(views.ok()) << views.error().message;
  const Pose X_BC = Pose(Eigen::Translation3d(s.eye.cast<double>()));
  ExpectEachFound(s, "vfh", [&](const std::string& label) {
    return RecognizeVfh(s.scene, s.models, views.value(), label, X_BC, s.config);
  });
}

TEST(BaselinesTest, LocalFeaturesFindEachProductOfASimpleSceneAndItsPose) {
  const SimpleScene s = MakeSimpleScene();
  ASSERT_EQ(s.scene.described.size(), s.labels.size());
  auto local = LocalLibrary::Build(s.models, LocalConfig{});
  ASSERT_TRUE(local.ok()) << local.error().message;
  const Pose X_BC = Pose(Eigen::Translation3d(s.eye.cast<double>()));
  ExpectEachFound(s, "local", [&](const std::string& label) {
    return RecognizeLocal(s.scene, s.models, local.value(), label, X_BC, s.config);
  });
}

TEST(BaselinesTest, BadSettingsAndUnknownTargetsAreNamed) {
  ModelLibrary empty;
  VfhConfig bad;
  bad.views = 1;
  EXPECT_FALSE(VfhLibrary::Build(empty, bad).ok());
  LocalConfig bad_local;
  bad_local.cg_threshold = 1;
  EXPECT_FALSE(LocalLibrary::Build(empty, bad_local).ok());
  auto views = VfhLibrary::Build(empty, VfhConfig{});
  EXPECT_FALSE(views.ok());  // no model, no view
  const SceneSegmentation scene;
  auto local = LocalLibrary::Build(empty, LocalConfig{});
  ASSERT_TRUE(local.ok());
  auto r = RecognizeLocal(scene, empty, local.value(), "ghost", Pose::Identity(), PipelineConfig{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'ghost'"), std::string::npos);
}

}  // namespace
}  // namespace restock
