#include "core/viz/recognition_pictures.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/viz/picture.h"

namespace restock {
namespace {

namespace fs = std::filesystem;

// A 10 cm box's faces sampled every 5 mm, on the grid's nodes or halfway between them: the model
// and its cluster are sampled apart, so that neither hides the other where they coincide.
Points BoxSurface(const Eigen::Vector3f& centre, bool between_nodes = false) {
  Points out;
  const int last = between_nodes ? 9 : 10;
  const float shift = between_nodes ? 0.5f : 0;
  for (int i = -10; i <= last; ++i)
    for (int j = -10; j <= last; ++j)
      for (int axis = 0; axis < 3; ++axis)
        for (float side : {-0.05f, 0.05f}) {
          Eigen::Vector3f p;
          p[axis] = side;
          p[(axis + 1) % 3] = 0.005f * (i + shift);
          p[(axis + 2) % 3] = 0.005f * (j + shift);
          out.push_back(centre + p);
        }
  return out;
}

struct PictureScene {
  SceneSegmentation segmentation;
  OrientedCloud raw_model;
  DescribedCloud model;
  Recognition recognition;
};

PictureScene BoxOnPlane() {
  PictureScene s;
  const Eigen::Vector3f where(0.6f, 0, 0.05f);
  const Points cluster = BoxSurface(where);
  Points plane;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) plane.push_back(Eigen::Vector3f(0.6f + 0.005f * i, 0.005f * j, 0));
  s.segmentation.after_pass_through = plane;
  s.segmentation.after_pass_through.insert(s.segmentation.after_pass_through.end(), cluster.begin(), cluster.end());
  s.segmentation.above_plane = cluster;
  s.segmentation.clusters = {cluster};
  s.segmentation.described = {DescribedCloud{OrientedCloud{cluster, {}}, {}}};
  s.raw_model.points = BoxSurface(Eigen::Vector3f::Zero(), true);
  s.model.cloud = s.raw_model;
  s.recognition.target = "box";
  s.recognition.recognized = true;
  s.recognition.cluster = 0;
  s.recognition.X_BO.block<3, 1>(0, 3) = where;
  s.recognition.X_BO_coarse.block<3, 1>(0, 3) = where + Eigen::Vector3f(0.02f, 0, 0);
  return s;
}

PointCloud CloudOf(const Points& points) {
  PointCloud c;
  c.points = points;
  return c;
}

// The pixels of exactly this colour (the layer drawn in it): how many, and their mean column and row.
struct ColourBlob {
  int pixels = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

ColourBlob FindColour(const Image& img, const Rgb& c) {
  ColourBlob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = &img.rgb[3 * (y * img.width + x)];
      if (p[0] != c[0] || p[1] != c[1] || p[2] != c[2]) continue;
      ++b.pixels;
      b.centre += Eigen::Vector2d(x, y);
    }
  if (b.pixels > 0) b.centre /= b.pixels;
  return b;
}

TEST(RecognitionPicturesTest, EveryFigureIsWrittenWithItsLayers) {
  const fs::path out = fs::path(::testing::TempDir()) / "recognition_pictures_all";
  fs::remove_all(out);
  fs::create_directories(out);
  const PictureScene s = BoxOnPlane();
  WriteRecognitionPictures(out, CloudOf(s.segmentation.after_pass_through), s.segmentation, s.raw_model, s.model,
                           s.recognition, Eigen::Vector3d(0, 0, 0.5));
  for (const char* name : {"stage1_scene.png", "stage2_pass_through.png", "stage3_plane_removed.png",
                           "stage4_clusters.png", "model_sampled.png", "model_prepared.png", "alignment_opransac.png",
                           "alignment_icp.png"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  auto icp = ReadPng((out / "alignment_icp.png").string());
  ASSERT_TRUE(icp.ok()) << icp.error().message;
  EXPECT_EQ(icp.value().width, 800);
  EXPECT_EQ(icp.value().height, 600);
  // The refined model (yellow) lies on the cluster (green); the coarse one (blue) 2 cm off it.
  const Rgb green{40, 170, 40};
  const ColourBlob cluster = FindColour(icp.value(), green), refined = FindColour(icp.value(), {230, 190, 20});
  EXPECT_GT(cluster.pixels, 1000);
  EXPECT_GT(refined.pixels, 1000);
  EXPECT_LT((refined.centre - cluster.centre).norm(), 3.0) << (refined.centre - cluster.centre).transpose();
  auto coarse = ReadPng((out / "alignment_opransac.png").string());
  ASSERT_TRUE(coarse.ok());
  const ColourBlob coarse_model = FindColour(coarse.value(), {40, 80, 220});
  EXPECT_GT(coarse_model.pixels, 1000);
  EXPECT_GT((coarse_model.centre - FindColour(coarse.value(), green).centre).norm(), 10.0) << (coarse_model.centre - FindColour(coarse.value(), green).centre).transpose();
}

TEST(RecognitionPicturesTest, NoAlignmentWithoutAChosenCluster) {
  const fs::path out = fs::path(::testing::TempDir()) / "recognition_pictures_none";
  fs::remove_all(out);
  fs::create_directories(out);
  PictureScene s = BoxOnPlane();
  s.recognition.recognized = false;
  s.recognition.cluster = -1;
  WriteRecognitionPictures(out, CloudOf(s.segmentation.after_pass_through), s.segmentation, s.raw_model, s.model,
                           s.recognition, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_TRUE(fs::exists(out / "stage4_clusters.png"));
  EXPECT_FALSE(fs::exists(out / "alignment_icp.png"));
  EXPECT_FALSE(fs::exists(out / "alignment_opransac.png"));
}

TEST(RecognitionPicturesTest, AFolderThatCannotBeWrittenIsNamed) {
  const PictureScene s = BoxOnPlane();
  const fs::path out = "/proc/restock_no_such_folder";
  try {
    WriteRecognitionPictures(out, CloudOf(s.segmentation.after_pass_through), s.segmentation, s.raw_model, s.model,
                             s.recognition, Eigen::Vector3d(0, 0, 0.5));
    FAIL() << "wrote into " << out;
  } catch (const RestockError& e) {
    EXPECT_NE(std::string(e.what()).find("stage1_scene.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace restock
