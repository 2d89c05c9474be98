#include "core/viz/picture.h"

#include <gtest/gtest.h>

#include <filesystem>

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

}  // namespace
}  // namespace restock
