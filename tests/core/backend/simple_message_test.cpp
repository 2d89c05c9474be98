#include "core/backend/simple_message.h"

#include <gtest/gtest.h>

#include <random>

namespace restock {
namespace simple_message {
namespace {

using Bytes = std::vector<uint8_t>;

// 4 bytes of an int32 or float32 as written by hand from the specification.
Bytes Le(uint32_t v) { return {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)}; }
Bytes Be(uint32_t v) { return {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)}; }
Bytes Cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
Bytes Zeros(size_t n) { return Bytes(n, 0); }

// IEEE-754 single bit patterns, from the standard.
constexpr uint32_t kOneF = 0x3F800000, kHalfF = 0x3F000000, kMinusTwoF = 0xC0000000;

TEST(SimpleMessageTest, MotionCtrlStartTrajModeGoldenLittleEndian) {
  MotionCtrl c;
  c.sequence = 7;
  c.command = kStartTrajMode;
  const Bytes golden = Cat({Le(64),               // length: 12 header + 52 body
                            Le(2001), Le(2), Le(0),  // MOTO_MOTION_CTRL, SERVICE_REQUEST, INVALID
                            Le(0), Le(7), Le(200121), Zeros(40)});
  EXPECT_EQ(Encode(Encode(c, ByteOrder::kLittleEndian), ByteOrder::kLittleEndian), golden);
  // Hex as MotoROS would send it: 40 00 00 00 d1 07 00 00 ...
  EXPECT_EQ(golden[4], 0xd1);
  EXPECT_EQ(golden[5], 0x07);
  EXPECT_EQ(golden[24], 0xb9);  // command at byte 24: 200121 = 0x00030db9
  EXPECT_EQ(golden[25], 0x0d);
  EXPECT_EQ(golden[26], 0x03);
}

TEST(SimpleMessageTest, JointTrajPtFullGoldenBigEndian) {
  JointTrajPtFull p;
  p.sequence = 3;
  p.valid_fields = kValidTime | kValidPosition | kValidVelocity;
  p.time = 0.5f;
  p.positions[0] = 1.0f;
  p.velocities[0] = -2.0f;
  const Bytes golden = Cat({Be(148), Be(14), Be(2), Be(0),     // 12 + 136 bytes
                            Be(0), Be(3), Be(7), Be(kHalfF),  // robot, sequence, fields, time
                            Be(kOneF), Zeros(36),             // positions
                            Be(kMinusTwoF), Zeros(36),        // velocities
                            Zeros(40)});                      // accelerations
  EXPECT_EQ(Encode(Encode(p, ByteOrder::kBigEndian), ByteOrder::kBigEndian), golden);
}

TEST(SimpleMessageTest, FeedbackStatusAndReplyGoldenLittleEndian) {
  JointFeedback f;
  f.valid_fields = kValidTime | kValidPosition;
  f.time = 1.0f;
  f.positions[6] = 0.5f;
  EXPECT_EQ(Encode(Encode(f, ByteOrder::kLittleEndian), ByteOrder::kLittleEndian),
            Cat({Le(144), Le(15), Le(1), Le(0), Le(0), Le(3), Le(kOneF), Zeros(24), Le(kHalfF), Zeros(12), Zeros(80)}));
  RobotStatus s{1, 0, 0, 0, 1, 2, 1};
  EXPECT_EQ(Encode(Encode(s, ByteOrder::kLittleEndian), ByteOrder::kLittleEndian),
            Cat({Le(40), Le(13), Le(1), Le(0), Le(1), Le(0), Le(0), Le(0), Le(1), Le(2), Le(1)}));
  MotionReply r;
  r.sequence = 9;
  r.command = kJointTrajPtFull;  // a trajectory point's reply names the message type
  r.result = kResultBusy;
  EXPECT_EQ(Encode(Encode(r, ByteOrder::kLittleEndian), ByteOrder::kLittleEndian),
            Cat({Le(72), Le(2002), Le(3), Le(1), Le(0), Le(9), Le(14), Le(1), Le(0), Zeros(40)}));
}

// Decoding what was encoded gives every field back, in both byte orders.
TEST(SimpleMessageTest, EveryBodyRoundTrips) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3, 3);
  for (ByteOrder order : {ByteOrder::kLittleEndian, ByteOrder::kBigEndian}) {
    JointTrajPtFull p;
    p.robot_id = 1, p.sequence = 12345, p.valid_fields = 15, p.time = 12.75f;
    for (int i = 0; i < kMaxJoints; ++i) p.positions[i] = u(rng), p.velocities[i] = u(rng), p.accelerations[i] = u(rng);
    const auto p2 = DecodeJointTrajPtFull(Encode(p, order), order);
    ASSERT_TRUE(p2.ok()) << p2.error().message;
    EXPECT_EQ(p2.value().sequence, 12345);
    EXPECT_EQ(p2.value().time, 12.75f);
    EXPECT_EQ(p2.value().positions, p.positions);
    EXPECT_EQ(p2.value().velocities, p.velocities);
    EXPECT_EQ(p2.value().accelerations, p.accelerations);

    JointFeedback f;
    f.valid_fields = 6, f.time = 3.5f, f.positions = p.positions, f.velocities = p.velocities;
    const auto f2 = DecodeJointFeedback(Encode(f, order), order);
    ASSERT_TRUE(f2.ok());
    EXPECT_EQ(f2.value().positions, f.positions);
    EXPECT_EQ(f2.value().time, 3.5f);

    const RobotStatus s{0, 1, 4321, 1, 0, 1, 0};
    const auto s2 = DecodeRobotStatus(Encode(s, order), order);
    ASSERT_TRUE(s2.ok());
    EXPECT_EQ(s2.value().error_code, 4321);
    EXPECT_EQ(s2.value().e_stopped, 1);
    EXPECT_EQ(s2.value().motion_possible, 0);

    MotionCtrl c;
    c.sequence = -4, c.command = kStopMotion;
    const auto c2 = DecodeMotionCtrl(Encode(c, order), order);
    ASSERT_TRUE(c2.ok());
    EXPECT_EQ(c2.value().sequence, -4);
    EXPECT_EQ(c2.value().command, kStopMotion);

    MotionReply r;
    r.command = kStartTrajMode, r.result = kResultNotReady, r.subcode = kNotReadyNotStarted;
    const auto r2 = DecodeMotionReply(Encode(r, order), order);
    ASSERT_TRUE(r2.ok());
    EXPECT_EQ(r2.value().subcode, kNotReadyNotStarted);
    EXPECT_EQ(r2.value().result, kResultNotReady);
  }
}

TEST(SimpleMessageTest, DecodersNameTheWrongTypeOrSize) {
  const auto order = ByteOrder::kLittleEndian;
  Message m = Encode(RobotStatus{}, order);
  const auto wrong_type = DecodeJointFeedback(m, order);
  ASSERT_FALSE(wrong_type.ok());
  EXPECT_EQ(wrong_type.error().message, "expected a JOINT_FEEDBACK message, got ROBOT_STATUS");
  m.body.pop_back();
  const auto short_body = DecodeRobotStatus(m, order);
  ASSERT_FALSE(short_body.ok());
  EXPECT_EQ(short_body.error().message, "ROBOT_STATUS body has 27 bytes, not 28");
  EXPECT_EQ(MsgTypeName(77), "message type 77");
}

// TCP may cut the stream anywhere: whole messages come out, in order, however it is cut.
TEST(SimpleMessageTest, FramerReassemblesAnyCutOfTheStream) {
  const auto order = ByteOrder::kBigEndian;
  Bytes stream;
  for (int k = 0; k < 20; ++k) {
    MotionCtrl c;
    c.sequence = k;
    const Bytes b = Encode(Encode(c, order), order);
    stream.insert(stream.end(), b.begin(), b.end());
    const Bytes f = Encode(Encode(JointFeedback{}, order), order);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    Framer framer(order, 1024);
    std::vector<Message> out;
    for (size_t at = 0; at < stream.size();) {
      const size_t n = std::min(stream.size() - at, size_t(1 + rng() % 200));
      framer.Append(stream.data() + at, n);
      at += n;
      for (;;) {
        auto next = framer.Next();
        ASSERT_TRUE(next.ok());
        if (!next.value()) break;
        out.push_back(*next.value());
      }
    }
    ASSERT_EQ(out.size(), 40u);
    for (int k = 0; k < 20; ++k) {
      EXPECT_EQ(DecodeMotionCtrl(out[2 * k], order).value().sequence, k);
      EXPECT_TRUE(DecodeJointFeedback(out[2 * k + 1], order).ok());
    }
    EXPECT_EQ(framer.buffered(), 0u);
  }
}

TEST(SimpleMessageTest, FramerRefusesLengthsOutsideTheHeaderAndTheLimit) {
  for (uint32_t length : {0u, 11u, 0xFFFFFFFFu /* -1 */, 1025u}) {
    Framer framer(ByteOrder::kLittleEndian, 1024);
    const Bytes b = Cat({Le(length), Zeros(12)});
    framer.Append(b.data(), b.size());
    const auto next = framer.Next();
    ASSERT_FALSE(next.ok()) << length;
    EXPECT_NE(next.error().message.find("simple message length " + std::to_string(int32_t(length))), std::string::npos)
        << next.error().message;
  }
  // A header-only message (PING) is whole at 12 bytes.
  Framer framer(ByteOrder::kLittleEndian, 1024);
  const Bytes ping = Cat({Le(12), Le(1), Le(2), Le(0)});
  framer.Append(ping.data(), ping.size());
  const auto next = framer.Next();
  ASSERT_TRUE(next.ok() && next.value());
  EXPECT_EQ(next.value()->type, kPing);
  EXPECT_TRUE(next.value()->body.empty());
}

}  // namespace
}  // namespace simple_message
}  // namespace restock
