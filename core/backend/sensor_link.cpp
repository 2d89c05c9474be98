#include "core/backend/sensor_link.h"

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace restock {
namespace sensor_link {
namespace {

using simple_message::Message;
using simple_message::Reader;
using simple_message::Writer;

constexpr uint32_t kMaxString = 64 << 10;
constexpr uint32_t kMaxItems = 64;
constexpr uint32_t kMaxTaxels = 4096;
constexpr uint32_t kMaxSide = 8192;

void String(Writer& w, const std::string& s) {
  w.U32(static_cast<uint32_t>(s.size()));
  w.Bytes(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

// A string, or "" with the reader failed when it is longer than the limit or than what is left.
std::string String(Reader& r) {
  const uint32_t n = r.U32();
  if (n > kMaxString) {
    r.Fail();
    return {};
  }
  const uint8_t* p = r.Bytes(n);
  return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}

// A count that must not exceed `limit`; a larger one fails the reader.
uint32_t Count(Reader& r, uint32_t limit) {
  const uint32_t n = r.U32();
  if (n > limit) {
    r.Fail();
    return 0;
  }
  return n;
}

void PoseField(Writer& w, const Pose& X) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) w.F64(X.matrix()(i, j));
}
Pose PoseField(Reader& r) {
  Pose X = Pose::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) X.matrix()(i, j) = r.F64();
  return X;
}

void Intrinsics(Writer& w, const CameraIntrinsics& k) {
  w.U32(static_cast<uint32_t>(k.width));
  w.U32(static_cast<uint32_t>(k.height));
  for (double v : {k.fx, k.fy, k.cx, k.cy}) w.F64(v);
}
CameraIntrinsics Intrinsics(Reader& r) {
  CameraIntrinsics k;
  const uint32_t width = r.U32(), height = r.U32();
  if (width > kMaxSide || height > kMaxSide) r.Fail();
  k.width = static_cast<int>(width);
  k.height = static_cast<int>(height);
  for (double* v : {&k.fx, &k.fy, &k.cx, &k.cy}) *v = r.F64();
  return k;
}

Message Framed(int32_t type, int32_t comm, int32_t reply, Writer& w) { return Message{type, comm, reply, w.Take()}; }

std::string TypeName(int32_t type) {
  switch (type) {
    case kHello: return "HELLO";
    case kGripperCommand: return "GRIPPER_COMMAND";
    case kGripperState: return "GRIPPER_STATE";
    case kProximity: return "PROXIMITY";
    case kCaptureRequest: return "CAPTURE_REQUEST";
    case kDepthFrame: return "DEPTH_FRAME";
    case kSimState: return "SIM_STATE";
    default: return simple_message::MsgTypeName(type);
  }
}

Expected<Reader> Body(const Message& m, int32_t type) {
  if (m.type != type)
    return MakeError(ErrorCode::kParseError, "sensor link: expected " + TypeName(type) + ", got " + TypeName(m.type));
  return Reader(m.body, kOrder);
}

// The decoded value once the whole body was read exactly; else an error naming the message.
template <typename T>
Expected<T> Finish(const Reader& r, int32_t type, T value) {
  if (r.failed())
    return MakeError(ErrorCode::kParseError, "sensor link: " + TypeName(type) + " is truncated or has a count over its limit");
  if (r.remaining() != 0)
    return MakeError(ErrorCode::kParseError, "sensor link: " + TypeName(type) + " has " + std::to_string(r.remaining()) +
                                                 " bytes after its last field");
  return value;
}

void Info(Writer& w, const BackendInfo& info) {
  w.U32(static_cast<uint32_t>(info.joints.size()));
  for (const JointInfo& j : info.joints) {
    String(w, j.name);
    w.F64(j.lower_rad);
    w.F64(j.upper_rad);
    w.F64(j.max_velocity_rad_s);
  }
  w.U32(static_cast<uint32_t>(info.cameras.size()));
  for (const CameraInfo& c : info.cameras) {
    String(w, c.name);
    Intrinsics(w, c.intrinsics);
    PoseField(w, c.X_BC_nominal);
    w.F64(c.min_range_m);
    w.F64(c.max_range_m);
  }
  w.U32(static_cast<uint32_t>(info.proximity.size()));
  for (const ProximityInfo& p : info.proximity) {
    String(w, p.name);
    String(w, p.frame);
    w.F64(p.max_range_m);
    w.F64(p.out_of_range_value_m);
  }
  for (double v : {info.command_period_s, info.gripper_max_opening_m, info.gripper_max_force_n}) w.F64(v);
  w.U32(static_cast<uint32_t>(info.taxel_rows));
  w.U32(static_cast<uint32_t>(info.taxel_cols));
  w.F64(info.taxel_pitch_m);
}

BackendInfo Info(Reader& r) {
  BackendInfo info;
  info.joints.resize(Count(r, kMaxItems));
  for (JointInfo& j : info.joints) {
    j.name = String(r);
    j.lower_rad = r.F64();
    j.upper_rad = r.F64();
    j.max_velocity_rad_s = r.F64();
  }
  info.cameras.resize(Count(r, kMaxItems));
  for (CameraInfo& c : info.cameras) {
    c.name = String(r);
    c.intrinsics = Intrinsics(r);
    c.X_BC_nominal = PoseField(r);
    c.min_range_m = r.F64();
    c.max_range_m = r.F64();
  }
  info.proximity.resize(Count(r, kMaxItems));
  for (ProximityInfo& p : info.proximity) {
    p.name = String(r);
    p.frame = String(r);
    p.max_range_m = r.F64();
    p.out_of_range_value_m = r.F64();
  }
  for (double* v : {&info.command_period_s, &info.gripper_max_opening_m, &info.gripper_max_force_n}) *v = r.F64();
  info.taxel_rows = static_cast<int>(Count(r, kMaxTaxels));
  info.taxel_cols = static_cast<int>(Count(r, kMaxTaxels));
  info.taxel_pitch_m = r.F64();
  return info;
}

}  // namespace

// ---- compression ----

std::vector<uint8_t> Deflate(const std::vector<uint8_t>& bytes) {
  uLongf size = compressBound(bytes.size());
  std::vector<uint8_t> out(size);
  // compress2 only fails for a short buffer or bad level, neither of which can happen here.
  if (compress2(out.data(), &size, bytes.data(), bytes.size(), 1) != Z_OK) std::abort();
  out.resize(size);
  return out;
}

Expected<std::vector<uint8_t>> Inflate(const uint8_t* data, size_t size, size_t expected_size) {
  std::vector<uint8_t> out(expected_size);
  uLongf got = expected_size;
  const int rc = uncompress(out.data(), &got, data, size);
  if (rc != Z_OK || got != expected_size)
    return MakeError(ErrorCode::kParseError, "sensor link: depth frame does not inflate to its " +
                                                 std::to_string(expected_size) + " bytes (zlib: " +
                                                 (rc == Z_OK ? "got " + std::to_string(got) + " bytes" : std::string(zError(rc))) + ")");
  return out;
}

// ---- messages ----

Message Encode(const Hello& m) {
  Writer w(kOrder);
  w.U16(m.major);
  w.U16(m.minor);
  return Framed(kHello, simple_message::kServiceRequest, simple_message::kReplyInvalid, w);
}

Message Encode(const HelloReply& m) {
  Writer w(kOrder);
  w.U16(m.major);
  w.U16(m.minor);
  Info(w, m.info);
  return Framed(kHello, simple_message::kServiceReply, simple_message::kReplySuccess, w);
}

Message Encode(const GripperCommand& m, double stamp_s) {
  Writer w(kOrder);
  w.F64(stamp_s);
  w.I32(m.mode == GripperCommand::Mode::kForce ? 1 : 0);
  w.F64(m.opening_m);
  w.F64(m.force_n);
  return Framed(kGripperCommand, simple_message::kTopic, simple_message::kReplyInvalid, w);
}

Message Encode(const GripperReading& m) {
  Writer w(kOrder);
  w.F64(m.stamp_s);
  w.F64(m.opening_m);
  for (const PadReading& p : m.pads) {
    for (double v : {p.normal_force_n, p.tangential_force_n.x(), p.tangential_force_n.y(), p.torsional_moment_nm}) w.F64(v);
    w.U32(static_cast<uint32_t>(p.taxel_pressure_pa.size()));
    for (float v : p.taxel_pressure_pa) w.F32(v);
  }
  return Framed(kGripperState, simple_message::kTopic, simple_message::kReplyInvalid, w);
}

Message Encode(const ProximityReading& m) {
  Writer w(kOrder);
  w.F64(m.stamp_s);
  for (double d : m.distance_m) w.F64(d);
  for (bool b : m.in_range) w.I32(b ? 1 : 0);
  return Framed(kProximity, simple_message::kTopic, simple_message::kReplyInvalid, w);
}

Message Encode(const CaptureRequest& m) {
  Writer w(kOrder);
  w.U32(m.sequence);
  String(w, m.camera);
  return Framed(kCaptureRequest, simple_message::kServiceRequest, simple_message::kReplyInvalid, w);
}

Message Encode(const CaptureReply& m, DepthEncoding encoding) {
  Writer w(kOrder);
  w.U32(m.sequence);
  if (!m.ok) {
    String(w, m.error);
    return Framed(kDepthFrame, simple_message::kServiceReply, simple_message::kReplyFailure, w);
  }
  w.F64(m.frame.stamp_s);
  String(w, m.frame.camera);
  Intrinsics(w, m.frame.image.intrinsics);
  w.U32(encoding);
  Writer pixels(kOrder);
  for (float d : m.frame.image.depth_m) {
    if (encoding == kFloat32Metres) {
      pixels.F32(d);
    } else {  // millimetres, rounded; 0 where there is no depth or it is beyond 65.535 m
      const double mm = std::isfinite(d) && d > 0 ? std::round(1000.0 * d) : 0;
      pixels.U16(static_cast<uint16_t>(mm > 65535 ? 0 : mm));
    }
  }
  const std::vector<uint8_t> packed = Deflate(pixels.Take());
  w.U32(static_cast<uint32_t>(packed.size()));
  w.Bytes(packed.data(), packed.size());
  return Framed(kDepthFrame, simple_message::kServiceReply, simple_message::kReplySuccess, w);
}

Message Encode(const SimState& m) {
  Writer w(kOrder);
  w.F64(m.stamp_s);
  w.U32(static_cast<uint32_t>(m.bytes.size()));
  w.Bytes(m.bytes.data(), m.bytes.size());
  return Framed(kSimState, simple_message::kTopic, simple_message::kReplyInvalid, w);
}

Expected<SimState> DecodeSimState(const Message& m) {
  auto r = Body(m, kSimState);
  if (!r.ok()) return r.error();
  SimState s;
  s.stamp_s = r.value().F64();
  const uint32_t n = r.value().U32();
  const uint8_t* p = r.value().Bytes(n);
  if (p) s.bytes.assign(p, p + n);
  return Finish(r.value(), kSimState, std::move(s));
}

Expected<Hello> DecodeHello(const Message& m) {
  auto r = Body(m, kHello);
  if (!r.ok()) return r.error();
  Hello h;
  h.major = r.value().U16();
  h.minor = r.value().U16();
  return Finish(r.value(), kHello, h);
}

Expected<HelloReply> DecodeHelloReply(const Message& m) {
  auto r = Body(m, kHello);
  if (!r.ok()) return r.error();
  HelloReply h;
  h.major = r.value().U16();
  h.minor = r.value().U16();
  if (h.major != kVersionMajor)
    return MakeError(ErrorCode::kUnavailable, "sensor link: the cell speaks version " + std::to_string(h.major) + "." +
                                                  std::to_string(h.minor) + ", this client version " +
                                                  std::to_string(kVersionMajor) + "." + std::to_string(kVersionMinor));
  h.info = Info(r.value());
  return Finish(r.value(), kHello, std::move(h));
}

Expected<GripperCommand> DecodeGripperCommand(const Message& m) {
  auto r = Body(m, kGripperCommand);
  if (!r.ok()) return r.error();
  GripperCommand c;
  r.value().F64();  // the stamp: for the log; the cell applies a command on arrival
  const int32_t mode = r.value().I32();
  if (mode != 0 && mode != 1) return MakeError(ErrorCode::kParseError, "sensor link: gripper mode " + std::to_string(mode) + " is not 0 (opening) or 1 (force)");
  c.mode = mode == 1 ? GripperCommand::Mode::kForce : GripperCommand::Mode::kOpening;
  c.opening_m = r.value().F64();
  c.force_n = r.value().F64();
  return Finish(r.value(), kGripperCommand, c);
}

Expected<GripperReading> DecodeGripperState(const Message& m) {
  auto r = Body(m, kGripperState);
  if (!r.ok()) return r.error();
  GripperReading g;
  g.stamp_s = r.value().F64();
  g.opening_m = r.value().F64();
  for (PadReading& p : g.pads) {
    p.normal_force_n = r.value().F64();
    p.tangential_force_n.x() = r.value().F64();
    p.tangential_force_n.y() = r.value().F64();
    p.torsional_moment_nm = r.value().F64();
    p.taxel_pressure_pa.resize(Count(r.value(), kMaxTaxels));
    for (float& v : p.taxel_pressure_pa) v = r.value().F32();
  }
  return Finish(r.value(), kGripperState, std::move(g));
}

Expected<ProximityReading> DecodeProximity(const Message& m) {
  auto r = Body(m, kProximity);
  if (!r.ok()) return r.error();
  ProximityReading p;
  p.stamp_s = r.value().F64();
  for (double& d : p.distance_m) d = r.value().F64();
  for (size_t k = 0; k < p.in_range.size(); ++k) p.in_range[k] = r.value().I32() != 0;
  return Finish(r.value(), kProximity, p);
}

Expected<CaptureRequest> DecodeCaptureRequest(const Message& m) {
  auto r = Body(m, kCaptureRequest);
  if (!r.ok()) return r.error();
  CaptureRequest c;
  c.sequence = r.value().U32();
  c.camera = String(r.value());
  return Finish(r.value(), kCaptureRequest, std::move(c));
}

Expected<CaptureReply> DecodeCaptureReply(const Message& m) {
  auto r = Body(m, kDepthFrame);
  if (!r.ok()) return r.error();
  Reader& in = r.value();
  CaptureReply c;
  c.sequence = in.U32();
  if (m.reply == simple_message::kReplyFailure) {
    c.ok = false;
    c.error = String(in);
    return Finish(in, kDepthFrame, std::move(c));
  }
  c.frame.stamp_s = in.F64();
  c.frame.camera = String(in);
  c.frame.image.intrinsics = Intrinsics(in);
  const uint32_t encoding = in.U32();
  const uint32_t packed_size = in.U32();
  const uint8_t* packed = in.Bytes(packed_size);
  if (in.failed() || in.remaining() != 0) return Finish(in, kDepthFrame, std::move(c));
  if (encoding != kFloat32Metres && encoding != kUint16Millimetres)
    return MakeError(ErrorCode::kParseError, "sensor link: depth encoding " + std::to_string(encoding) + " is not 1 (float32 m) or 2 (uint16 mm)");
  const size_t pixels = static_cast<size_t>(c.frame.image.intrinsics.width) * c.frame.image.intrinsics.height;
  const size_t width = encoding == kFloat32Metres ? 4 : 2;
  auto raw = Inflate(packed, packed_size, pixels * width);
  if (!raw.ok()) return raw.error();
  Reader px(raw.value(), kOrder);
  c.frame.image.depth_m.resize(pixels);
  for (float& d : c.frame.image.depth_m) {
    if (encoding == kFloat32Metres) {
      d = px.F32();
    } else {
      const uint16_t mm = px.U16();
      d = mm == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(mm / 1000.0);
    }
  }
  return c;
}

}  // namespace sensor_link
}  // namespace restock
