#include "core/perception/opransac.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "core/catalog/product_catalog.h"
#include "core/io/pcd_io.h"
#include "core/perception/features.h"
#include "core/perception/icp.h"
#include "core/perception/segmentation.h"
#include "tests/build_paths.h"

namespace restock {
namespace {

constexpr double kTransTol_m = 0.002;  // required: a moved, cropped PC-model recovered within 2 mm
constexpr double kRotTol_deg = 1.0;    // and 1 degree


OrientedCloud Model(int set, const std::string& label) {
  auto catalog = LoadCatalog(CatalogPath(restock::testing::AssetsDir(), set));
  auto m = ReadPcModel(catalog.value().Find(label)->pc_model_path);
  EXPECT_TRUE(m.ok());
  return m.value();
}

// What a camera at `eye` sees of the model placed at X: the surface facing it, with everything
// below `bottom_z` hidden (as by a product standing in front).
Points PartialView(const OrientedCloud& model, const Eigen::Isometry3f& X, const Eigen::Vector3f& eye, float bottom_z) {
  Points out;
  for (size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3f p = X * model.points[i];
    const Eigen::Vector3f n = X.linear() * model.normals[i];
    if (n.dot(eye - p) > 0 && p.z() > bottom_z) out.push_back(p);
  }
  return out;
}

double RotationErrorDeg(const Eigen::Matrix3f& a, const Eigen::Matrix3f& b) {
  return Eigen::AngleAxisf(a.transpose() * b).angle() * 180.0 / M_PI;
}

TEST(OpransacTest, PaperMethodRecoversAMovedCroppedModel) {
  const PipelineConfig config;
  const OrientedCloud model = Model(1, "spray_bottle");  // no symmetry: the pose is unique
  Eigen::Isometry3f X_true = Eigen::Isometry3f::Identity();
  X_true.linear() = (Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ()) *
                     Eigen::AngleAxisf(0.15f, Eigen::Vector3f::UnitX())).toRotationMatrix();
  X_true.translation() = Eigen::Vector3f(0.5f, 0.1f, 0.02f);
  const Eigen::Vector3f eye(1.2f, 0.3f, 0.4f);
  OrientedCloud cluster_raw;
  cluster_raw.points = PartialView(model, X_true, eye, 0.06f);
  ASSERT_GT(cluster_raw.size(), 1000u);

  auto cluster = PrepareForMatching(cluster_raw, config, eye);
  auto prepared_model = PrepareForMatching(model, config, std::nullopt);
  ASSERT_TRUE(cluster.ok()) << cluster.error().message;
  ASSERT_TRUE(prepared_model.ok()) << prepared_model.error().message;

  const auto t0 = std::chrono::steady_clock::now();
  auto result = MakePaperOpransac()->Run(prepared_model.value(), {cluster.value()}, config.opransac);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_TRUE(result.value().recognized) << result.value().fitness;
  auto refined = RefineIcp(prepared_model.value().cloud, cluster.value().cloud, result.value().X_CM, config.icp);
  ASSERT_TRUE(refined.ok());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Eigen::Matrix4f X = refined.value().X_CM;
  const double trans = (X.block<3, 1>(0, 3) - X_true.translation()).norm();
  const double rot = RotationErrorDeg(X.block<3, 3>(0, 0), X_true.linear());
  std::cout << "[measured] fitness " << result.value().fitness << ", error " << trans * 1000 << " mm, "
            << rot << " deg, " << seconds << " s\n";
  EXPECT_LT(trans, kTransTol_m);
  EXPECT_LT(rot, kRotTol_deg);
}

TEST(OpransacTest, BadInputIsNamed) {
  const PipelineConfig config;
  DescribedCloud empty;
  auto r = MakePaperOpransac()->Run(empty, {}, config.opransac);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("PC-model"), std::string::npos);
  auto unknown = MakeOpransac("magic");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("'magic'"), std::string::npos);
}

}  // namespace
}  // namespace restock

namespace restock {
namespace {

TEST(OpransacTest, FastIsDeterministicAcrossThreadCountsAndPlacesAndRecoversThePose) {
  const PipelineConfig config;
  const OrientedCloud model = Model(1, "spray_bottle");
  Eigen::Isometry3f X_true = Eigen::Isometry3f::Identity();
  X_true.linear() = Eigen::AngleAxisf(-0.9f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  X_true.translation() = Eigen::Vector3f(0.45f, -0.2f, 0.0f);
  const Eigen::Vector3f eye(1.1f, 0.0f, 0.3f);
  OrientedCloud raw;
  raw.points = PartialView(model, X_true, eye, 0.04f);
  auto cluster = PrepareForMatching(raw, config, eye);
  auto prepared = PrepareForMatching(model, config, std::nullopt);
  ASSERT_TRUE(cluster.ok() && prepared.ok());
  // A second, unrelated cluster: the model must still choose the right one.
  OrientedCloud other_raw;
  other_raw.points = PartialView(Model(1, "coke_bottle"), Eigen::Isometry3f(Eigen::Translation3f(0.5f, 0.25f, 0)), eye, 0.0f);
  auto other = PrepareForMatching(other_raw, config, eye);
  ASSERT_TRUE(other.ok());
  const std::vector<DescribedCloud> clusters{other.value(), cluster.value()};

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = MakeFastOpransac()->Run(prepared.value(), clusters, config.opransac, eye);
  omp_set_num_threads(std::max(2, threads));
  auto two = MakeFastOpransac()->Run(prepared.value(), clusters, config.opransac, eye);
  omp_set_num_threads(threads);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one.value().cluster, 1);
  EXPECT_EQ(one.value().cluster, two.value().cluster);
  EXPECT_EQ(one.value().fitness, two.value().fitness);
  EXPECT_TRUE(one.value().X_CM.isApprox(two.value().X_CM, 0.0f));
  // A different seed is a different random stream, and still finds the product.
  OpransacConfig other_seed = config.opransac;
  other_seed.seed = 99;
  auto three = MakeFastOpransac()->Run(prepared.value(), clusters, other_seed, eye);
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(three.value().cluster, 1);

  // A cluster aligned alone gets what it gets among the others (its stream is keyed by its points,
  // not its place): the identity check's scores then do not depend on which target asked first.
  auto alone = MakeFastOpransac()->Run(prepared.value(), {cluster.value()}, config.opransac, eye);
  ASSERT_TRUE(alone.ok());
  const ClusterAlignment& among = one.value().per_cluster[1];
  EXPECT_EQ(alone.value().per_cluster[0].score, among.score);
  ASSERT_EQ(alone.value().per_cluster[0].alternatives.size(), among.alternatives.size());
  for (size_t k = 0; k < among.alternatives.size(); ++k)
    EXPECT_TRUE(alone.value().per_cluster[0].alternatives[k].isApprox(among.alternatives[k], 0.0f)) << k;

  auto refined = RefineIcp(prepared.value().cloud, cluster.value().cloud, one.value().X_CM, config.icp);
  ASSERT_TRUE(refined.ok());
  const Eigen::Matrix4f X = refined.value().X_CM;
  const double trans = (X.block<3, 1>(0, 3) - X_true.translation()).norm();
  const double rot = RotationErrorDeg(X.block<3, 3>(0, 0), X_true.linear());
  std::cout << "[measured] fast: error " << trans * 1000 << " mm, " << rot << " deg\n";
  EXPECT_LT(trans, kTransTol_m);
  EXPECT_LT(rot, kRotTol_deg);
}

}  // namespace
}  // namespace restock
