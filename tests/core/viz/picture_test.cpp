#include "core/viz/picture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace restock {
namespace {

TEST(PictureTest, DepthPictureMapsNearToDarkBlueAndInvalidToBlack) {
  DepthImage d;
  d.intrinsics = IntrinsicsFromFovy(100, 50, 45);
  d.depth_m.assign(100 * 50, 0.5f);
  d.depth_m[0] = NAN;
  d.depth_m[1] = 1.5f;
  const Image img = DepthPicture(d, 0.5, 1.5);
  EXPECT_GT(img.width, 100);  // the scale bar is appended on the right
  EXPECT_EQ(img.Get(0, 0), (Rgb{0, 0, 0}));
  EXPECT_EQ(img.Get(2, 0), Turbo(0.0));
  EXPECT_EQ(img.Get(1, 0), Turbo(1.0));
  const auto path = (std::filesystem::temp_directory_path() / "restock_picture_test.png").string();
  ASSERT_TRUE(WritePng(img, path).ok());
  EXPECT_GT(std::filesystem::file_size(path), 100u);
}

TEST(PictureTest, SplatDrawsTheNearerPointOnTop) {
  SplatView view;
  view.intrinsics = IntrinsicsFromFovy(40, 40, 60);
  view.X_FV = Pose::Identity();
  view.point_radius_px = 0;
  const std::vector<Eigen::Vector3f> pts{{0, 0, 2}, {0, 0, 1}};
  const Image img = SplatPoints(pts, {{255, 0, 0}, {0, 255, 0}}, view);
  EXPECT_EQ(img.Get(20, 20), (Rgb{0, 255, 0}));
}

// A PNG written and read back is the same image; a 4 x 2 block averages to its mean colour.
TEST(PictureTest, PngsRoundTripAndDownscalingAveragesBlocks) {
  Image img(8, 4, {0, 0, 0});
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 8; u += 2) img.Set(u, v, {200, 100, 40});  // every other column
  const std::string path = (std::filesystem::temp_directory_path() / "restock_picture_roundtrip.png").string();
  ASSERT_TRUE(WritePng(img, path).ok());
  const auto back = ReadPng(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().rgb, img.rgb);
  const Image small = Downscaled(img, 4);  // factor 2
  ASSERT_EQ(small.width, 4);
  ASSERT_EQ(small.height, 2);
  EXPECT_EQ(small.Get(1, 1), (Rgb{100, 50, 20}));
  EXPECT_EQ(EncodePng(img).substr(1, 3), "PNG");
  std::ofstream(path) << "not a png";
  EXPECT_FALSE(ReadPng(path).ok());
  EXPECT_NE(ReadPng(path).error().message.find(path), std::string::npos);
}

}  // namespace
}  // namespace restock
