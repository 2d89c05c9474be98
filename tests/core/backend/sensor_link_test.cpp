#include "core/backend/sensor_link.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace restock {
namespace sensor_link {
namespace {

using simple_message::Message;
using Bytes = std::vector<uint8_t>;

Bytes Le32(uint32_t v) { return {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)}; }
Bytes Le64(double d) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  Bytes out;
  for (int i = 0; i < 8; ++i) out.push_back(uint8_t(v >> (8 * i)));
  return out;
}
Bytes Cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
Bytes Wire(const Message& m) { return simple_message::Encode(m, kOrder); }

// Written from docs/backend.md's tables.
TEST(SensorLinkTest, HelloAndProximityGolden) {
  EXPECT_EQ(Wire(Encode(Hello{})), Cat({Le32(16), Le32(1900), Le32(2), Le32(0), {1, 0, 0, 0}}));
  ProximityReading p;
  p.stamp_s = 2.5;
  p.distance_m = {0.1, 0.2, 0.25, 0.3};
  p.in_range = {true, false, true, false};
  EXPECT_EQ(Wire(Encode(p)), Cat({Le32(12 + 8 + 32 + 16), Le32(1903), Le32(1), Le32(0), Le64(2.5), Le64(0.1), Le64(0.2),
                                  Le64(0.25), Le64(0.3), Le32(1), Le32(0), Le32(1), Le32(0)}));
}

BackendInfo SampleInfo() {
  BackendInfo info;
  info.joints = {{"S", -3.1, 3.1, 3.5}, {"L", -1.9, 1.9, 3.5}};
  CameraInfo cam;
  cam.name = "tray";
  cam.intrinsics = {640, 480, 525.5, 525.25, 320, 240};
  cam.X_BC_nominal = Pose(Eigen::AngleAxisd(0.3, Vec3(0, 1, 0)));
  cam.X_BC_nominal.translation() = Vec3(0.5, -0.1, 0.9);
  cam.min_range_m = 0.2, cam.max_range_m = 3;
  info.cameras = {cam};
  info.proximity = {{"prox1", "finger_left", 0.3, 0.31}};
  info.command_period_s = 0.02;
  info.gripper_max_opening_m = 0.055;
  info.gripper_max_force_n = 30;
  info.taxel_rows = 5, info.taxel_cols = 5, info.taxel_pitch_m = 0.0034;
  return info;
}

TEST(SensorLinkTest, EveryMessageRoundTripsExactly) {
  const auto hello = DecodeHello(Encode(Hello{}));
  ASSERT_TRUE(hello.ok());
  EXPECT_EQ(hello.value().major, kVersionMajor);

  HelloReply reply;
  reply.info = SampleInfo();
  const auto r = DecodeHelloReply(Encode(reply));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const BackendInfo& info = r.value().info;
  ASSERT_EQ(info.joints.size(), 2u);
  EXPECT_EQ(info.joints[1].name, "L");
  EXPECT_EQ(info.joints[1].upper_rad, 1.9);
  ASSERT_EQ(info.cameras.size(), 1u);
  EXPECT_EQ(info.cameras[0].intrinsics.fy, 525.25);
  EXPECT_TRUE(info.cameras[0].X_BC_nominal.isApprox(SampleInfo().cameras[0].X_BC_nominal, 0));
  EXPECT_EQ(info.proximity[0].frame, "finger_left");
  EXPECT_EQ(info.taxel_pitch_m, 0.0034);
  EXPECT_EQ(info.gripper_max_force_n, 30);

  GripperCommand cmd;
  cmd.mode = GripperCommand::Mode::kForce;
  cmd.force_n = 7.25;
  const auto c = DecodeGripperCommand(Encode(cmd, 1.0));
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value().mode, GripperCommand::Mode::kForce);
  EXPECT_EQ(c.value().force_n, 7.25);

  GripperReading g;
  g.stamp_s = 3.02;
  g.opening_m = 0.031;
  g.pads[1].normal_force_n = 4.5;
  g.pads[1].tangential_force_n = {0.25, -0.5};
  g.pads[1].torsional_moment_nm = 0.001;
  g.pads[1].taxel_pressure_pa.assign(25, 1500.5f);
  const auto g2 = DecodeGripperState(Encode(g));
  ASSERT_TRUE(g2.ok()) << g2.error().message;
  EXPECT_EQ(g2.value().opening_m, 0.031);
  EXPECT_EQ(g2.value().pads[1].tangential_force_n.y(), -0.5);
  EXPECT_EQ(g2.value().pads[1].taxel_pressure_pa, g.pads[1].taxel_pressure_pa);
  EXPECT_TRUE(g2.value().pads[0].taxel_pressure_pa.empty());

  const auto q = DecodeCaptureRequest(Encode(CaptureRequest{42, "workspace"}));
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q.value().sequence, 42u);
  EXPECT_EQ(q.value().camera, "workspace");
}

DepthFrame NoisyFrame(int width, int height, uint32_t seed) {
  DepthFrame f;
  f.stamp_s = 12.34;
  f.camera = "tray";
  f.image.intrinsics = {width, height, 500, 500, width / 2.0, height / 2.0};
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, 0.002f);
  for (int i = 0; i < width * height; ++i)
    f.image.depth_m.push_back(i % 17 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.8f + noise(rng));
  return f;
}

// Float frames come back bit for bit, NaN holes included, and smaller than raw.
TEST(SensorLinkTest, DepthFramesAreLossless) {
  CaptureReply reply;
  reply.sequence = 3;
  reply.frame = NoisyFrame(64, 48, 1);
  const Message m = Encode(reply);
  EXPECT_LT(m.body.size(), 64u * 48u * 4u);
  const auto back = DecodeCaptureReply(m);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back.value().ok);
  EXPECT_EQ(back.value().sequence, 3u);
  EXPECT_EQ(back.value().frame.camera, "tray");
  EXPECT_EQ(back.value().frame.stamp_s, 12.34);
  const auto& a = reply.frame.image.depth_m;
  const auto& b = back.value().frame.image.depth_m;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

// Millimetre frames keep every whole-millimetre depth a 16-bit camera gives; no depth is 0.
TEST(SensorLinkTest, MillimetreFramesKeepWholeMillimetres) {
  CaptureReply reply;
  reply.frame = NoisyFrame(16, 8, 2);
  for (float& d : reply.frame.image.depth_m)
    if (std::isfinite(d)) d = static_cast<float>(std::round(d * 1000) / 1000.0);
  const auto back = DecodeCaptureReply(Encode(reply, kUint16Millimetres));
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (size_t i = 0; i < reply.frame.image.depth_m.size(); ++i) {
    const float d = reply.frame.image.depth_m[i], e = back.value().frame.image.depth_m[i];
    if (std::isnan(d)) {
      EXPECT_TRUE(std::isnan(e));
    } else {
      EXPECT_EQ(e, static_cast<float>(std::round(d * 1000) / 1000.0)) << i;
    }
  }
}

TEST(SensorLinkTest, FailedCaptureCarriesItsReason) {
  CaptureReply reply;
  reply.sequence = 9;
  reply.ok = false;
  reply.error = "no camera 'roof' (cameras: tray, workspace)";
  const Message m = Encode(reply);
  EXPECT_EQ(m.reply, simple_message::kReplyFailure);
  const auto back = DecodeCaptureReply(m);
  ASSERT_TRUE(back.ok());
  EXPECT_FALSE(back.value().ok);
  EXPECT_EQ(back.value().error, reply.error);
}

TEST(SensorLinkTest, MalformedMessagesAreNamedErrors) {
  auto expect_error = [](const auto& decoded, const std::string& part) {
    ASSERT_FALSE(decoded.ok());
    EXPECT_NE(decoded.error().message.find(part), std::string::npos) << decoded.error().message;
  };
  // Wrong type, truncation, trailing bytes.
  expect_error(DecodeProximity(Encode(Hello{})), "expected PROXIMITY, got HELLO");
  Message prox = Encode(ProximityReading{});
  prox.body.pop_back();
  expect_error(DecodeProximity(prox), "PROXIMITY is truncated");
  prox.body.insert(prox.body.end(), {0, 0});
  expect_error(DecodeProximity(prox), "1 bytes after its last field");
  // A taxel count over the limit is refused before anything is allocated for it.
  GripperReading g;
  Message gm = Encode(g);
  const Bytes huge = Le32(1u << 30);
  std::copy(huge.begin(), huge.end(), gm.body.begin() + 16 + 32);  // the first pad's count
  expect_error(DecodeGripperState(gm), "GRIPPER_STATE is truncated or has a count over its limit");
  // A frame that does not inflate to width x height pixels.
  CaptureReply frame;
  frame.frame = NoisyFrame(8, 8, 3);
  Message fm = Encode(frame);
  fm.body[8 + 4 + 4 + 4] = 9;  // width 8 -> 9
  expect_error(DecodeCaptureReply(fm), "does not inflate to its 288 bytes");
  // Another major version, and a bad gripper mode.
  HelloReply other;
  other.major = 2;
  expect_error(DecodeHelloReply(Encode(other)), "the cell speaks version 2.0, this client version 1.0");
  Message cm = Encode(GripperCommand{}, 0);
  cm.body[8] = 7;
  expect_error(DecodeGripperCommand(cm), "gripper mode 7");
}

// Random bodies under every sensor-link type decode to a value or a named error, never a crash.
TEST(SensorLinkTest, RandomBodiesNeverCrash) {
  std::mt19937 rng(17);
  int errors = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Message m;
    m.type = 1900 + static_cast<int32_t>(rng() % 6);
    m.reply = static_cast<int32_t>(rng() % 3);
    m.body.resize(rng() % 200);
    for (auto& b : m.body) b = static_cast<uint8_t>(rng());
    bool ok = true;
    switch (m.type) {
      case kHello: ok = DecodeHello(m).ok() && DecodeHelloReply(m).ok(); break;
      case kGripperCommand: ok = DecodeGripperCommand(m).ok(); break;
      case kGripperState: ok = DecodeGripperState(m).ok(); break;
      case kProximity: ok = DecodeProximity(m).ok(); break;
      case kCaptureRequest: ok = DecodeCaptureRequest(m).ok(); break;
      case kDepthFrame: ok = DecodeCaptureReply(m).ok(); break;
    }
    errors += !ok;
  }
  EXPECT_GT(errors, 2900);  // almost every random body is malformed, and says so
}

}  // namespace
}  // namespace sensor_link
}  // namespace restock
