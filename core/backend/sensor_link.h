// The restock sensor link, version 1: what a robot controller does not carry (the sensorized
// gripper, the four proximity sensors, the depth cameras, and the cell's description) on one TCP
// connection beside the controller's two (docs/backend.md has the byte tables).
//
// It reuses Simple Message's framing (simple_message.h: int32 length, type, comm type, reply code),
// so one framer and one field codec serve all three links, and a Simple Message tool can split
// its stream. Its message types are the block 1900-1999, which no vendor reserves in
// simple_message.h (SwRI 1000, UR 1100, Adept 1200, ABB 1300, FANUC 1400, Motoman 2000); it runs
// on its own port, so it never meets a controller's own types. Byte order: little-endian, always.
// Every topic carries the stamp of the one clock that stamps the joint feedback.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/backend/robot_backend.h"
#include "core/backend/simple_message.h"

namespace restock {
namespace sensor_link {

constexpr uint16_t kVersionMajor = 1;  // a client refuses a server of another major version
constexpr uint16_t kVersionMinor = 0;
constexpr int kPort = 50242;
constexpr simple_message::ByteOrder kOrder = simple_message::ByteOrder::kLittleEndian;
constexpr int32_t kMaxLength = 64 << 20;  // a 1280 x 1024 float frame fits uncompressed

enum MsgType : int32_t {
  kHello = 1900,           // request: version; reply: version and the cell's BackendInfo
  kGripperCommand = 1901,  // topic, client to cell
  kGripperState = 1902,    // topic, cell to client, every cycle
  kProximity = 1903,       // topic, cell to client, every cycle
  kCaptureRequest = 1904,  // request: a camera's name
  kDepthFrame = 1905,      // reply to kCaptureRequest
  kSimState = 1950,        // topic, simulator only: its whole state each cycle, for the judge
};

/// The depth frame's pixel encoding after inflating.
enum DepthEncoding : uint32_t {
  kFloat32Metres = 1,     // IEEE-754 float32 per pixel, NaN for no depth: what the simulator has
  kUint16Millimetres = 2, // uint16 per pixel, 0 for no depth: what most real depth cameras give
};

struct Hello {
  uint16_t major = kVersionMajor, minor = kVersionMinor;
};

struct HelloReply {
  uint16_t major = kVersionMajor, minor = kVersionMinor;
  BackendInfo info;
};

/// A capture request; `sequence` is echoed in the frame or the failure that answers it.
struct CaptureRequest {
  uint32_t sequence = 0;
  std::string camera;
};

/// A frame, or why there is none (reply code FAILURE): `error` names the camera and the cause.
struct CaptureReply {
  uint32_t sequence = 0;
  bool ok = true;
  std::string error;
  DepthFrame frame;
};

/// A simulator's state at `stamp_s`, as bytes only the simulator interprets (sim/cell/truth_snapshot.h):
/// how a judge in the client sees the served world's ground truth. A real cell never sends it.
struct SimState {
  double stamp_s = 0;
  std::vector<uint8_t> bytes;
};

// Encoders give the whole message (header fields set); decoders check type, sizes and counts and
// name what is wrong. A decoded message is bounded: strings under 64 KiB, at most 64 joints,
// cameras and sensors, 4096 taxels a pad, frames under 8192 pixels a side.
simple_message::Message Encode(const Hello& m);
simple_message::Message Encode(const HelloReply& m);
simple_message::Message Encode(const GripperCommand& m, double stamp_s);
simple_message::Message Encode(const GripperReading& m);
simple_message::Message Encode(const ProximityReading& m);
simple_message::Message Encode(const CaptureRequest& m);
simple_message::Message Encode(const CaptureReply& m, DepthEncoding encoding = kFloat32Metres);
simple_message::Message Encode(const SimState& m);

Expected<Hello> DecodeHello(const simple_message::Message& m);
Expected<HelloReply> DecodeHelloReply(const simple_message::Message& m);
Expected<GripperCommand> DecodeGripperCommand(const simple_message::Message& m);
Expected<GripperReading> DecodeGripperState(const simple_message::Message& m);
Expected<ProximityReading> DecodeProximity(const simple_message::Message& m);
Expected<CaptureRequest> DecodeCaptureRequest(const simple_message::Message& m);
Expected<CaptureReply> DecodeCaptureReply(const simple_message::Message& m);
Expected<SimState> DecodeSimState(const simple_message::Message& m);

/// zlib's deflate of `bytes` (level 1: a 640 x 480 frame in a few ms) and its inverse, which
/// refuses output other than `expected_size` bytes.
std::vector<uint8_t> Deflate(const std::vector<uint8_t>& bytes);
Expected<std::vector<uint8_t>> Inflate(const uint8_t* data, size_t size, size_t expected_size);

}  // namespace sensor_link
}  // namespace restock
