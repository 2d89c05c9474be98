#include "core/backend/simple_message.h"

#include <cstring>

namespace restock {
namespace simple_message {

// ---- field codec ----

void Writer::Raw(uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) {
    const int shift = order_ == ByteOrder::kLittleEndian ? 8 * i : 8 * (bytes - 1 - i);
    out_.push_back(static_cast<uint8_t>(v >> shift));
  }
}
void Writer::I32(int32_t v) { Raw(static_cast<uint32_t>(v), 4); }
void Writer::U32(uint32_t v) { Raw(v, 4); }
void Writer::U16(uint16_t v) { Raw(v, 2); }
void Writer::F32(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  Raw(bits, 4);
}
void Writer::F64(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  Raw(bits, 8);
}
void Writer::Bytes(const uint8_t* data, size_t size) { out_.insert(out_.end(), data, data + size); }

uint64_t Reader::Raw(int bytes) {
  if (failed_ || bytes_.size() - at_ < static_cast<size_t>(bytes)) {
    failed_ = true;
    return 0;
  }
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) {
    const int shift = order_ == ByteOrder::kLittleEndian ? 8 * i : 8 * (bytes - 1 - i);
    v |= static_cast<uint64_t>(bytes_[at_ + i]) << shift;
  }
  at_ += bytes;
  return v;
}
int32_t Reader::I32() { return static_cast<int32_t>(static_cast<uint32_t>(Raw(4))); }
uint32_t Reader::U32() { return static_cast<uint32_t>(Raw(4)); }
uint16_t Reader::U16() { return static_cast<uint16_t>(Raw(2)); }
float Reader::F32() {
  const uint32_t bits = static_cast<uint32_t>(Raw(4));
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}
double Reader::F64() {
  const uint64_t bits = Raw(8);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}
const uint8_t* Reader::Bytes(size_t size) {
  if (failed_ || bytes_.size() - at_ < size) {
    failed_ = true;
    return nullptr;
  }
  const uint8_t* p = bytes_.data() + at_;
  at_ += size;
  return p;
}

// ---- framing ----

std::vector<uint8_t> Encode(const Message& m, ByteOrder order) {
  Writer w(order);
  w.I32(static_cast<int32_t>(kHeaderBytes + m.body.size()));
  w.I32(m.type);
  w.I32(m.comm);
  w.I32(m.reply);
  w.Bytes(m.body.data(), m.body.size());
  return w.Take();
}

void Framer::Append(const uint8_t* data, size_t size) {
  // Drop what was consumed before growing, so a long-lived stream does not keep every byte.
  if (read_ > 0 && read_ == buffer_.size()) {
    buffer_.clear();
    read_ = 0;
  } else if (read_ > (1u << 16)) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(read_));
    read_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

Expected<std::optional<Message>> Framer::Next() {
  if (buffered() < static_cast<size_t>(kPrefixBytes)) return std::optional<Message>();
  const std::vector<uint8_t> prefix(buffer_.begin() + static_cast<std::ptrdiff_t>(read_),
                                    buffer_.begin() + static_cast<std::ptrdiff_t>(read_ + kPrefixBytes));
  const int32_t length = Reader(prefix, order_).I32();
  if (length < kHeaderBytes || length > max_length_)
    return MakeError(ErrorCode::kParseError, "simple message length " + std::to_string(length) +
                                                 " is outside [" + std::to_string(kHeaderBytes) + ", " +
                                                 std::to_string(max_length_) + "] bytes");
  if (buffered() < static_cast<size_t>(kPrefixBytes + length)) return std::optional<Message>();
  const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(read_ + kPrefixBytes);
  const std::vector<uint8_t> header(begin, begin + kHeaderBytes);
  Reader r(header, order_);
  Message m;
  m.type = r.I32();
  m.comm = r.I32();
  m.reply = r.I32();
  m.body.assign(begin + kHeaderBytes, begin + length);
  read_ += static_cast<size_t>(kPrefixBytes + length);
  return std::optional<Message>(std::move(m));
}

// ---- bodies ----

namespace {

void Joints(Writer& w, const JointArray& a) {
  for (float v : a) w.F32(v);
}
void Joints(Reader& r, JointArray& a) {
  for (float& v : a) v = r.F32();
}

Message Framed(int32_t type, int32_t comm, int32_t reply, Writer& w) {
  return Message{type, comm, reply, w.Take()};
}

// The body's bytes after checking the message's type and size.
Expected<Reader> BodyOf(const Message& m, int32_t type, size_t size, ByteOrder order) {
  if (m.type != type)
    return MakeError(ErrorCode::kParseError, "expected a " + MsgTypeName(type) + " message, got " + MsgTypeName(m.type));
  if (m.body.size() != size)
    return MakeError(ErrorCode::kParseError, MsgTypeName(type) + " body has " + std::to_string(m.body.size()) +
                                                 " bytes, not " + std::to_string(size));
  return Reader(m.body, order);
}

constexpr size_t kJointArrayBytes = 4 * kMaxJoints;

}  // namespace

Message Encode(const JointTrajPtFull& p, ByteOrder order) {
  Writer w(order);
  w.I32(p.robot_id);
  w.I32(p.sequence);
  w.I32(p.valid_fields);
  w.F32(p.time);
  Joints(w, p.positions);
  Joints(w, p.velocities);
  Joints(w, p.accelerations);
  return Framed(kJointTrajPtFull, kServiceRequest, kReplyInvalid, w);
}

Message Encode(const JointFeedback& f, ByteOrder order) {
  Writer w(order);
  w.I32(f.robot_id);
  w.I32(f.valid_fields);
  w.F32(f.time);
  Joints(w, f.positions);
  Joints(w, f.velocities);
  Joints(w, f.accelerations);
  return Framed(kJointFeedback, kTopic, kReplyInvalid, w);
}

Message Encode(const RobotStatus& s, ByteOrder order) {
  Writer w(order);
  for (int32_t v : {s.drives_powered, s.e_stopped, s.error_code, s.in_error, s.in_motion, s.mode, s.motion_possible})
    w.I32(v);
  return Framed(kRobotStatus, kTopic, kReplyInvalid, w);
}

Message Encode(const MotionCtrl& c, ByteOrder order) {
  Writer w(order);
  w.I32(c.robot_id);
  w.I32(c.sequence);
  w.I32(c.command);
  Joints(w, c.data);
  return Framed(kMotoMotionCtrl, kServiceRequest, kReplyInvalid, w);
}

Message Encode(const MotionReply& r, ByteOrder order) {
  Writer w(order);
  w.I32(r.robot_id);
  w.I32(r.sequence);
  w.I32(r.command);
  w.I32(r.result);
  w.I32(r.subcode);
  Joints(w, r.data);
  return Framed(kMotoMotionReply, kServiceReply, kReplySuccess, w);
}

Expected<JointTrajPtFull> DecodeJointTrajPtFull(const Message& m, ByteOrder order) {
  auto r = BodyOf(m, kJointTrajPtFull, 16 + 3 * kJointArrayBytes, order);
  if (!r.ok()) return r.error();
  JointTrajPtFull p;
  p.robot_id = r.value().I32();
  p.sequence = r.value().I32();
  p.valid_fields = r.value().I32();
  p.time = r.value().F32();
  Joints(r.value(), p.positions);
  Joints(r.value(), p.velocities);
  Joints(r.value(), p.accelerations);
  return p;
}

Expected<JointFeedback> DecodeJointFeedback(const Message& m, ByteOrder order) {
  auto r = BodyOf(m, kJointFeedback, 12 + 3 * kJointArrayBytes, order);
  if (!r.ok()) return r.error();
  JointFeedback f;
  f.robot_id = r.value().I32();
  f.valid_fields = r.value().I32();
  f.time = r.value().F32();
  Joints(r.value(), f.positions);
  Joints(r.value(), f.velocities);
  Joints(r.value(), f.accelerations);
  return f;
}

Expected<RobotStatus> DecodeRobotStatus(const Message& m, ByteOrder order) {
  auto r = BodyOf(m, kRobotStatus, 28, order);
  if (!r.ok()) return r.error();
  RobotStatus s;
  for (int32_t* v : {&s.drives_powered, &s.e_stopped, &s.error_code, &s.in_error, &s.in_motion, &s.mode, &s.motion_possible})
    *v = r.value().I32();
  return s;
}

Expected<MotionCtrl> DecodeMotionCtrl(const Message& m, ByteOrder order) {
  auto r = BodyOf(m, kMotoMotionCtrl, 12 + kJointArrayBytes, order);
  if (!r.ok()) return r.error();
  MotionCtrl c;
  c.robot_id = r.value().I32();
  c.sequence = r.value().I32();
  c.command = r.value().I32();
  Joints(r.value(), c.data);
  return c;
}

Expected<MotionReply> DecodeMotionReply(const Message& m, ByteOrder order) {
  auto r = BodyOf(m, kMotoMotionReply, 20 + kJointArrayBytes, order);
  if (!r.ok()) return r.error();
  MotionReply p;
  p.robot_id = r.value().I32();
  p.sequence = r.value().I32();
  p.command = r.value().I32();
  p.result = r.value().I32();
  p.subcode = r.value().I32();
  Joints(r.value(), p.data);
  return p;
}

std::string MsgTypeName(int32_t type) {
  switch (type) {
    case kPing: return "PING";
    case kRobotStatus: return "ROBOT_STATUS";
    case kJointTrajPtFull: return "JOINT_TRAJ_PT_FULL";
    case kJointFeedback: return "JOINT_FEEDBACK";
    case kMotoMotionCtrl: return "MOTO_MOTION_CTRL";
    case kMotoMotionReply: return "MOTO_MOTION_REPLY";
    default: return "message type " + std::to_string(type);
  }
}

std::string MotionResultName(int32_t result) {
  switch (result) {
    case kResultSuccess: return "SUCCESS";
    case kResultBusy: return "BUSY";
    case kResultFailure: return "FAILURE";
    case kResultInvalid: return "INVALID";
    case kResultAlarm: return "ALARM";
    case kResultNotReady: return "NOT_READY";
    case kResultMpFailure: return "MP_FAILURE";
    default: return "result " + std::to_string(result);
  }
}

}  // namespace simple_message
}  // namespace restock
