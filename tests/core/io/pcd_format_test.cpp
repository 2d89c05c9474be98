#include "core/io/pcd_format.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "core/io/pcd_io.h"

namespace restock {
namespace {

const std::string kPath = "test.pcd";

std::string Header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, int width, int height, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size +
         "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
         std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(width * height) +
         "\nDATA " + data + "\n";
}

template <typename T>
void Append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::string ErrorOf(const std::string& bytes) {
  auto t = DecodePcd(bytes, kPath);
  return t.ok() ? "no error" : t.error().message;
}

// x y z as floats, a uint8 label, a two-element double descriptor and a padding byte: the
// spec's field kinds, point-major (binary).
TEST(PcdFormatTest, BinaryRecordsOfEveryFieldKindDecode) {
  std::string f = Header("x y z label desc _", "4 4 4 1 8 1", "F F F U F U", "1 1 1 1 2 1", 2, 1, "binary");
  for (int p = 0; p < 2; ++p) {
    Append(f, 0.5f + p);
    Append(f, -1.25f);
    Append(f, p == 1 ? std::numeric_limits<float>::quiet_NaN() : 2.0f);
    Append(f, static_cast<uint8_t>(200 + p));
    Append(f, 3.5 * p);
    Append(f, -7.0);
    Append(f, static_cast<uint8_t>(0));
  }
  auto t = DecodePcd(f, kPath);
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t.value().stride, 7u);
  const std::vector<double>& v = t.value().values;
  EXPECT_EQ(v[0], 0.5);
  EXPECT_EQ(v[3], 200);
  EXPECT_EQ(v[5], -7.0);
  EXPECT_EQ(v[7], 1.5);
  EXPECT_TRUE(std::isnan(v[9]));  // a missing point stays NaN
  EXPECT_EQ(v[10], 201);
  EXPECT_EQ(v[11], 3.5);
}

TEST(PcdFormatTest, AsciiAndOurOwnWriterRoundTrip) {
  auto a = DecodePcd(Header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii") + "1 2 3\n\n4 5 nan\n", kPath);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a.value().values[3], 4);
  EXPECT_TRUE(std::isnan(a.value().values[5]));
  // binary_compressed, field-major after LZF, as PCL writes the PC-models.
  std::vector<SurfacePoint> model;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 500; ++i) model.push_back({Eigen::Vector3f(u(rng), u(rng), u(rng)), Eigen::Vector3f(0, 0, 1)});
  const std::string path = (std::filesystem::temp_directory_path() / "restock_pcd_format_model.pcd").string();
  ASSERT_TRUE(WritePcd(model, path).ok());
  auto back = ReadPcModel(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().points.size(), model.size());
  for (size_t i = 0; i < model.size(); ++i) {
    EXPECT_EQ(back.value().points[i], model[i].position);
    EXPECT_EQ(back.value().normals[i], model[i].normal);
  }
}

TEST(PcdFormatTest, BadFilesAreRefusedWithWhatIsWrong) {
  const std::string good = Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "binary");
  struct Case {
    std::string bytes, message;
  };
  std::string overflow = Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "binary");
  overflow.replace(overflow.find("WIDTH 1"), 7, "WIDTH 99999999999999999999999");
  std::string billion = Header("x y z", "4 4 4", "F F F", "1 1 1", 1000000, 1000, "binary");
  std::string infinite = good;
  for (float v : {1.0f, std::numeric_limits<float>::infinity(), 2.0f}) Append(infinite, v);
  std::string lying = Header("x y z", "4 4 4", "F F F", "1 1 1", 100, 1, "binary_compressed");
  Append(lying, uint32_t{1000000});  // more compressed bytes than the file holds
  Append(lying, uint32_t{1200});
  std::string corrupt = Header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "binary_compressed");
  Append(corrupt, uint32_t{4});
  Append(corrupt, uint32_t{24});
  corrupt += std::string("\xff\xff\xff\xff", 4);  // a back-reference before the start
  std::string bomb = Header("x y z", "4 4 4", "F F F", "1 1 1", 1000000, 1, "binary_compressed");
  Append(bomb, uint32_t{10});
  Append(bomb, uint32_t{12000000});
  bomb += std::string(10, '\0');
  const std::vector<Case> cases = {
      {"", "the file is empty"},
      {std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "is this a PCD file?"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", "ends before its DATA line"},
      {Header("x y z", "4 4", "F F F", "1 1 1", 1, 1, "binary"), "SIZE has 2 entries for 3 FIELDS"},
      {Header("x y z", "4 4 3", "F F F", "1 1 1", 1, 1, "binary"), "field 'z': TYPE F of SIZE 3"},
      {Header("x y z", "4 4 4", "F F F", "1 1 0", 1, 1, "binary"), "field 'z': COUNT '0'"},
      {Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "lzma"), "'lzma' is not ascii"},
      {overflow, "expected one whole number below 2^32"},
      {billion, "claims 1000000000 points, over the limit"},
      {good + std::string(8, '\0'), "claims 12 data bytes, the file holds 8"},
      {infinite, "point 0, field 'y': infinite value"},
      {lying, "claims 1000000 bytes, the file holds 0"},
      {corrupt, "corrupt (LZF)"},
      {bomb, "more than LZF can"},
      {Header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii") + "1 2 3\n", "claims 2 points, the data holds 1"},
      {Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 two 3\n", "'two' is not a number"},
      {Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2\n", "point 0 has 2 values, not 3"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.bytes);
    EXPECT_NE(e.find(kPath), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.message << " | " << e;
  }
}

// The hardening's first finding: an empty file or random bytes named .pcd crashed PCL's reader (exit 139).
TEST(PcdFormatTest, EmptyAndRandomFilesAreErrorsNotCrashes) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string empty = (dir / "restock_empty_cloud.pcd").string();
  std::ofstream(empty).close();
  auto e = ReadPcd(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find(empty), std::string::npos);
  std::mt19937 rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(static_cast<size_t>(rng() % 4096), '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    if (trial % 2) bytes = Header("x y z", "4 4 4", "F F F", "1 1 1", 1 + rng() % 50, 1,
                                  trial % 4 == 1 ? "binary" : "binary_compressed") + bytes;
    const std::string path = (dir / "restock_random_cloud.pcd").string();
    std::ofstream(path, std::ios::binary) << bytes;
    auto r = ReadPcd(path);  // must return, ok or not
    if (!r.ok()) {
      const std::string& m = r.error().message;
      EXPECT_NE(m.find(path), std::string::npos) << m;
      // The file's bytes are quoted printable: a message is safe for a terminal or a log.
      EXPECT_TRUE(std::all_of(m.begin(), m.end(), [](char c) { return c >= 0x20 && c < 0x7f; })) << m;
    }
  }
}

}  // namespace
}  // namespace restock
