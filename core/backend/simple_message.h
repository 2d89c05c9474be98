// The ROS-Industrial Simple Message protocol (REP-I0004; the simple_message package of
// ros-industrial/industrial_core), as the MotoROS driver on Yaskawa FS100/DX200/YRC1000 controllers
// speaks it (motoman_driver/MotoPlus/SimpleMessage.h). One message on the wire:
//
//   int32 length             bytes that follow (header + body), not counting itself
//   int32 msg_type           MsgType
//   int32 comm_type          CommType
//   int32 reply_code         ReplyCode (service replies only; else 0)
//   body                     fixed per message type; int32 and IEEE-754 float32 fields
//
// Byte order is not fixed by the protocol (ros-industrial/rep#4): MotoROS sends the controller's
// native little-endian, FANUC and other drivers big-endian, so it is a parameter here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace restock {
namespace simple_message {

enum class ByteOrder { kLittleEndian, kBigEndian };

/// Message types: the standard ones we use, then Motoman's (MOTOMAN_MSG_BEGIN = 2000).
enum MsgType : int32_t {
  kPing = 1,
  kRobotStatus = 13,         // STATUS in industrial_core
  kJointTrajPtFull = 14,
  kJointFeedback = 15,
  kMotoMotionCtrl = 2001,
  kMotoMotionReply = 2002,
};

enum CommType : int32_t { kCommInvalid = 0, kTopic = 1, kServiceRequest = 2, kServiceReply = 3 };
enum ReplyCode : int32_t { kReplyInvalid = 0, kReplySuccess = 1, kReplyFailure = 2 };

/// MOTO_MOTION_CTRL commands (SmCommandType).
enum MotionCommand : int32_t {
  kCheckMotionReady = 200101,
  kCheckQueueCount = 200102,
  kStopMotion = 200111,
  kStartServos = 200112,
  kStopServos = 200113,
  kResetAlarm = 200114,
  kStartTrajMode = 200121,
  kStopTrajMode = 200122,
  kDisconnect = 200130,
};

/// MOTO_MOTION_REPLY results (SmResultType) and the sub-codes we produce.
enum MotionResult : int32_t {
  kResultSuccess = 0,  // also TRUE
  kResultBusy = 1,     // queue full: send the point again
  kResultFailure = 2,  // also FALSE
  kResultInvalid = 3,
  kResultAlarm = 4,
  kResultNotReady = 5,
  kResultMpFailure = 6,
};
enum MotionSubcode : int32_t {
  kInvalidSequence = 3005,
  kInvalidDataStartPos = 3011,
  kInvalidDataPosition = 3012,
  kInvalidDataSpeed = 3013,
  kInvalidDataInsufficient = 3015,
  kInvalidDataTime = 3016,
  kNotReadyUnspecified = 5000,
  kNotReadyNotStarted = 5008,
};

/// The valid_fields bit mask of trajectory points and feedback.
enum ValidFields : int32_t { kValidTime = 1, kValidPosition = 2, kValidVelocity = 4, kValidAcceleration = 8 };

constexpr int kMaxJoints = 10;        // ROS_MAX_JOINT: every joint array has 10 slots
constexpr int kPrefixBytes = 4;
constexpr int kHeaderBytes = 12;
constexpr int kMotionPort = 50240;    // MotoROS's motion server
constexpr int kStatePort = 50241;     // and its state server

/// A message as framed: header fields and the body's bytes, already in wire order.
struct Message {
  int32_t type = 0;
  int32_t comm = kCommInvalid;
  int32_t reply = kReplyInvalid;
  std::vector<uint8_t> body;
};

/// The message with its length prefix, ready for the socket.
std::vector<uint8_t> Encode(const Message& message, ByteOrder order);

/// Splits a byte stream into messages. TCP delivers any cut of the stream; `Append` takes what
/// arrived and `Next` returns each message once it is whole. A length below the header's 12 bytes
/// or above `max_length` is an error (the stream cannot be resynchronised after it).
class Framer {
 public:
  Framer(ByteOrder order, int32_t max_length) : order_(order), max_length_(max_length) {}
  void Append(const uint8_t* data, size_t size);
  /// The next whole message, nothing yet, or the error that ends the stream.
  Expected<std::optional<Message>> Next();
  size_t buffered() const { return buffer_.size() - read_; }

 private:
  ByteOrder order_;
  int32_t max_length_;
  std::vector<uint8_t> buffer_;
  size_t read_ = 0;
};

// ---- bodies ----

using JointArray = std::array<float, kMaxJoints>;

/// JOINT_TRAJ_PT_FULL (14): one point of a streamed trajectory; 136-byte body.
struct JointTrajPtFull {
  int32_t robot_id = 0;   // group: 0 is the first robot
  int32_t sequence = 0;   // 0: the first point, which must match the robot's position
  int32_t valid_fields = 0;
  float time = 0;         // s since the trajectory's first point
  JointArray positions{}, velocities{}, accelerations{};  // rad, rad/s, rad/s^2, base to tool
};

/// JOINT_FEEDBACK (15): the joints as measured; 132-byte body.
struct JointFeedback {
  int32_t robot_id = 0;
  int32_t valid_fields = 0;
  float time = 0;         // the controller's clock [s]
  JointArray positions{}, velocities{}, accelerations{};
};

/// STATUS (13): tri-states are -1 unknown, 0 false, 1 true; mode -1 unknown, 1 manual, 2 auto.
struct RobotStatus {
  int32_t drives_powered = -1, e_stopped = -1, error_code = 0, in_error = -1, in_motion = -1,
          mode = -1, motion_possible = -1;
};

/// MOTO_MOTION_CTRL (2001): a motion-control request; 52-byte body.
struct MotionCtrl {
  int32_t robot_id = 0;
  int32_t sequence = 0;   // echoed in the reply
  int32_t command = 0;    // MotionCommand
  JointArray data{};      // unused by the commands we send
};

/// MOTO_MOTION_REPLY (2002): the answer to a MOTION_CTRL or a JOINT_TRAJ_PT_FULL; 60-byte body.
struct MotionReply {
  int32_t robot_id = 0;
  int32_t sequence = 0;
  int32_t command = 0;    // the request's command, or the message type it answers (14)
  int32_t result = kResultSuccess;
  int32_t subcode = 0;
  JointArray data{};
};

/// Encoders: each gives the message with the header MotoROS uses for it.
Message Encode(const JointTrajPtFull& point, ByteOrder order);  // service request
Message Encode(const JointFeedback& feedback, ByteOrder order);  // topic
Message Encode(const RobotStatus& status, ByteOrder order);      // topic
Message Encode(const MotionCtrl& request, ByteOrder order);      // service request
Message Encode(const MotionReply& reply, ByteOrder order);       // service reply, success

/// Decoders: each checks the message type and the exact body size, naming what is wrong.
Expected<JointTrajPtFull> DecodeJointTrajPtFull(const Message& m, ByteOrder order);
Expected<JointFeedback> DecodeJointFeedback(const Message& m, ByteOrder order);
Expected<RobotStatus> DecodeRobotStatus(const Message& m, ByteOrder order);
Expected<MotionCtrl> DecodeMotionCtrl(const Message& m, ByteOrder order);
Expected<MotionReply> DecodeMotionReply(const Message& m, ByteOrder order);

/// "JOINT_TRAJ_PT_FULL", "MOTO_MOTION_REPLY", or the number for a type we do not know.
std::string MsgTypeName(int32_t type);
/// "SUCCESS", "BUSY", "INVALID" ... for a MotionResult.
std::string MotionResultName(int32_t result);

// ---- field codec, shared with the sensor link ----

/// Appends fixed-width fields in one byte order.
class Writer {
 public:
  explicit Writer(ByteOrder order) : order_(order) {}
  void I32(int32_t v);
  void U32(uint32_t v);
  void U16(uint16_t v);
  void F32(float v);
  void F64(double v);
  void Bytes(const uint8_t* data, size_t size);
  std::vector<uint8_t> Take() { return std::move(out_); }

 private:
  void Raw(uint64_t v, int bytes);
  ByteOrder order_;
  std::vector<uint8_t> out_;
};

/// Reads fixed-width fields; reading past the end sets `failed()` and yields zeros, so a decoder
/// checks once at the end instead of after every field.
class Reader {
 public:
  Reader(const std::vector<uint8_t>& bytes, ByteOrder order) : bytes_(bytes), order_(order) {}
  int32_t I32();
  uint32_t U32();
  uint16_t U16();
  float F32();
  double F64();
  /// The next `size` bytes, or null (and failed) when fewer remain.
  const uint8_t* Bytes(size_t size);
  size_t remaining() const { return failed_ ? 0 : bytes_.size() - at_; }
  bool failed() const { return failed_; }
  /// Marks the input bad (a count over its limit), as running out of bytes would.
  void Fail() { failed_ = true; }

 private:
  uint64_t Raw(int bytes);
  const std::vector<uint8_t>& bytes_;
  ByteOrder order_;
  size_t at_ = 0;
  bool failed_ = false;
};

}  // namespace simple_message
}  // namespace restock
