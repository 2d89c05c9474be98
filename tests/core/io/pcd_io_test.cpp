#include "core/io/pcd_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace restock {
namespace {

TEST(PcdIoTest, OrganizedCloudRoundTripKeepsShapeAndNaNs) {
  PointCloud c;
  c.width = 3;
  c.height = 2;
  for (int i = 0; i < 6; ++i) c.points.emplace_back(0.1f * i, -0.2f * i, 0.5f + i);
  c.points[4] = Eigen::Vector3f(NAN, NAN, NAN);
  const auto path = (std::filesystem::temp_directory_path() / "restock_pcd_test.pcd").string();
  ASSERT_TRUE(WritePcd(c, path).ok());
  auto back = ReadPcd(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().width, 3);
  EXPECT_EQ(back.value().height, 2);
  EXPECT_EQ(back.value().points[2], c.points[2]);
  EXPECT_FALSE(back.value().points[4].allFinite());
}

TEST(PcdIoTest, ErrorsNameThePath) {
  auto missing = ReadPcd("/nonexistent/cloud.pcd");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/cloud.pcd"), std::string::npos);
  PointCloud empty;
  EXPECT_FALSE(WritePcd(empty, "/tmp/restock_empty.pcd").ok());
}

}  // namespace
}  // namespace restock
