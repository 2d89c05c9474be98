#include "sim/sensors/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "sim/sensors/ground_truth.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

constexpr double kPlaneTol = 0.001;   // required: metric depth of a plane within 1 mm
constexpr double kCornerTol = 0.002;  // required: deprojected box corners within 2 mm

TEST(RendererTest, PlaneAtKnownDistanceRendersToMetricDepth) {
  auto world = testing::BuildWorld(testing::DataFile("depth_plane.yaml"));
  GlContext gl;
  Renderer r(gl, *world);
  const DepthImage d = r.RenderDepth(0);
  // The camera is 0.5 m above the deck top: every pixel's depth along the axis is 0.5 m.
  const double expected = 0.35 - world->layout().tray_top_z();
  int checked = 0;
  double worst = 0;
  for (int v = 0; v < d.intrinsics.height; v += 4)
    for (int u = 0; u < d.intrinsics.width; u += 4) {
      const float z = d.at(u, v);
      ASSERT_TRUE(std::isfinite(z)) << u << "," << v;
      worst = std::max(worst, std::fabs(z - expected));
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, kPlaneTol);
}

// Least-squares plane n.p = c through points.
std::pair<Vec3, double> FitPlane(const std::vector<Vec3>& pts) {
  Vec3 mean = Vec3::Zero();
  for (const auto& p : pts) mean += p;
  mean /= pts.size();
  Eigen::MatrixXd A(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) A.row(i) = (pts[i] - mean).transpose();
  const Vec3 n = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeThinV).matrixV().col(2);
  return {n, n.dot(mean)};
}

TEST(RendererTest, DeprojectedBoxFacesMeetAtTheTrueCorners) {
  auto world = testing::BuildWorld(testing::DataFile("box_corners.yaml"), 0.3);
  GlContext gl;
  Renderer r(gl, *world);
  const DepthImage d = r.RenderDepth(0);
  const SegmentationImage seg = r.RenderSegmentation(0);
  const std::vector<int> labels = InstanceLabels(*world, seg);
  const ProductTruth truth = TrueProductPoses(*world).at(0);
  const Pose X_BC = LookAt(world->scenario().cameras[0].position, world->scenario().cameras[0].look_at);
  const PointCloud cloud_B = Transform(Deproject(d), X_BC);
  const Vec3 half(0.04, 0.03, 0.05);  // box G: 0.08 x 0.06 x 0.10 m, origin at the base centre

  // Partition the box's measured points by the face they lie on (the truth only sorts them).
  std::vector<Vec3> faces[6];  // +x -x +y -y +z -z in the box frame
  for (size_t i = 0; i < cloud_B.points.size(); ++i) {
    if (labels[i] != 0 || !cloud_B.points[i].allFinite()) continue;
    const Vec3 p_O = truth.X_BO.inverse() * cloud_B.points[i].cast<double>() - Vec3(0, 0, half.z());
    const Vec3 rel = p_O.cwiseAbs() - half;
    int axis;
    rel.maxCoeff(&axis);
    if (std::fabs(rel[axis]) > 0.003) continue;
    // Keep clear of the edges, where a pixel straddles two faces.
    const Vec3 inner = p_O.cwiseAbs();
    bool near_edge = false;
    for (int k = 0; k < 3; ++k) near_edge |= k != axis && inner[k] > half[k] - 0.004;
    if (near_edge) continue;
    faces[2 * axis + (p_O[axis] < 0)].push_back(cloud_B.points[i].cast<double>());
  }
  // The top and the two faces turned towards the camera are seen; each fits a plane.
  std::vector<int> seen;
  for (int f = 0; f < 6; ++f)
    if (faces[f].size() > 200) seen.push_back(f);
  ASSERT_EQ(seen.size(), 3u);
  Eigen::Matrix3d N;
  Vec3 c;
  Vec3 corner_O;
  for (int k = 0; k < 3; ++k) {
    const auto [n, off] = FitPlane(faces[seen[k]]);
    N.row(k) = n.transpose();
    c[k] = off;
    const int axis = seen[k] / 2;
    corner_O[axis] = (seen[k] % 2 ? -1 : 1) * half[axis];
  }
  const Vec3 measured = N.colPivHouseholderQr().solve(c);
  const Vec3 expected = truth.X_BO * (corner_O + Vec3(0, 0, half.z()));
  EXPECT_LT((measured - expected).norm(), kCornerTol)
      << "measured " << measured.transpose() << " expected " << expected.transpose();
}

TEST(RendererTest, SegmentationLabelsTheProductWhereItStands) {
  auto world = testing::BuildWorld(testing::DataFile("box_corners.yaml"));
  GlContext gl;
  Renderer r(gl, *world);
  const SegmentationImage seg = r.RenderSegmentation(0);
  const std::vector<int> labels = InstanceLabels(*world, seg);
  // The box centre projects onto a pixel labelled with the box.
  const ProductTruth t = TrueProductPoses(*world).at(0);
  const auto& cam = world->scenario().cameras[0];
  const Vec3 p_C = LookAt(cam.position, cam.look_at).inverse() * (t.X_BO * Vec3(0, 0, 0.05));
  const CameraIntrinsics K = r.Intrinsics(0);
  const int u = static_cast<int>(K.fx * p_C.x() / p_C.z() + K.cx);
  const int v = static_cast<int>(K.fy * p_C.y() / p_C.z() + K.cy);
  EXPECT_EQ(labels[static_cast<size_t>(v) * K.width + u], 0);
  EXPECT_EQ(labels[0], -1);  // the image corner shows no product
}

// The capture renders depth and labels in one pass when the camera model needs the surfaces: its
// depth must be the depth pass's, pixel for pixel, and its labels the labelling pass's.
TEST(RendererTest, OnePassGivesTheDepthPassesDepthAndTheLabellingPassesLabels) {
  auto world = testing::BuildWorld(testing::DataFile("box_corners.yaml"));
  GlContext gl;
  Renderer r(gl, *world);
  const DepthImage depth = r.RenderDepth(0);
  const SegmentationImage labels = r.RenderSegmentation(0);
  SegmentationImage both_labels;
  const DepthImage both = r.RenderDepth(0, &both_labels);
  ASSERT_EQ(both.depth_m.size(), depth.depth_m.size());
  size_t finite = 0;
  for (size_t i = 0; i < depth.depth_m.size(); ++i) {
    const float a = depth.depth_m[i], b = both.depth_m[i];
    ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << "pixel " << i << ": " << a << " against " << b;
    finite += std::isfinite(a);
  }
  EXPECT_GT(finite, depth.depth_m.size() / 2);
  EXPECT_EQ(both_labels.body, labels.body);
}

}  // namespace
}  // namespace restock
