#include "hal/can_protocol/drive_protocol.h"

#include <cmath>

#include "hal/can_protocol/emcy_codes.h"
#include "hal/can_protocol/sequence.h"

namespace llrr::hal {
namespace {

constexpr std::int16_t kInvalidRaw16 = -32768;  // reserved on the wire: "no valid value"

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::int16_t get_i16(const std::uint8_t* p) noexcept { return static_cast<std::int16_t>(get_u16(p)); }
void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_i16(std::uint8_t* p, std::int16_t v) noexcept { put_u16(p, static_cast<std::uint16_t>(v)); }

// Rounds `value * scale` to an int16 in [-32767, 32767]; false if non-finite or outside.
bool to_raw16(double value, double scale, std::int16_t& raw) noexcept {
  if (!std::isfinite(value)) return false;
  const double r = std::nearbyint(value * scale);
  if (r < -32767.0 || r > 32767.0) return false;
  raw = static_cast<std::int16_t>(r);
  return true;
}

void start_frame(CanFrame& f, std::uint32_t id, std::uint8_t len) noexcept {
  f = CanFrame{};
  f.id = id;
  f.len = len;
}

constexpr std::uint8_t kEnableMask = 0x07;  // bit j: enable joint j
constexpr std::uint16_t kJointSensorOkBit = 1u << kJointSensorWireBits;  // bit 14
constexpr std::uint16_t kJointSensorReservedBit = 1u << 15;

}  // namespace

const char* to_string(DecodeResult r) noexcept {
  switch (r) {
    case DecodeResult::kOk: return "ok";
    case DecodeResult::kUnknownId: return "unknown id";
    case DecodeResult::kBadLength: return "bad length";
    case DecodeResult::kOutOfRange: return "out of range";
    case DecodeResult::kReservedBits: return "reserved bits set";
    case DecodeResult::kInconsistent: return "inconsistent fields";
    case DecodeResult::kUnsupported: return "unsupported frame format";
    case DecodeResult::kWrongKind: return "wrong frame kind";
  }
  return "invalid result";
}

const char* frame_name(FrameType t) noexcept {
  static constexpr const char* kFeedback[] = {"FEEDBACK_HIP", "FEEDBACK_KNEE", "FEEDBACK_ANKLE"};
  static constexpr const char* kEmcy[] = {"EMCY_HIP", "EMCY_KNEE", "EMCY_ANKLE"};
  static constexpr const char* kHeartbeat[] = {"HEARTBEAT_HIP", "HEARTBEAT_KNEE", "HEARTBEAT_ANKLE"};
  static constexpr const char* kJointSensor[] = {"JOINT_SENSOR_HIP", "JOINT_SENSOR_KNEE", "JOINT_SENSOR_ANKLE"};
  static constexpr const char* kSdoRequest[] = {"SDO_REQUEST_HIP", "SDO_REQUEST_KNEE", "SDO_REQUEST_ANKLE"};
  static constexpr const char* kSdoResponse[] = {"SDO_RESPONSE_HIP", "SDO_RESPONSE_KNEE", "SDO_RESPONSE_ANKLE"};
  const auto j = static_cast<std::size_t>(t.joint);
  if (j >= kJointCount) return "INVALID";
  switch (t.kind) {
    case FrameKind::kNmt: return "NMT";
    case FrameKind::kSync: return "SYNC";
    case FrameKind::kCommand: return "COMMAND";
    case FrameKind::kFeedback: return kFeedback[j];
    case FrameKind::kEmcy: return kEmcy[j];
    case FrameKind::kHeartbeat: return kHeartbeat[j];
    case FrameKind::kJointSensor: return kJointSensor[j];
    case FrameKind::kSdoRequest: return kSdoRequest[j];
    case FrameKind::kSdoResponse: return kSdoResponse[j];
  }
  return "INVALID";
}

bool DriveProtocol::classify(std::uint32_t id, FrameType& out) const noexcept {
  if (id == kNmtId) {
    out = {FrameKind::kNmt, Joint::kHip};
    return true;
  }
  if (id == config_.command_id) {
    out = {FrameKind::kCommand, Joint::kHip};
    return true;
  }
  if (config_.sync_enabled && id == config_.sync_id) {
    out = {FrameKind::kSync, Joint::kHip};
    return true;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const DriveBusConfig& d = config_.drives[j];
    const auto joint = static_cast<Joint>(j);
    if (id == d.feedback_id) {
      out = {FrameKind::kFeedback, joint};
      return true;
    }
    if (id == d.emcy_id) {
      out = {FrameKind::kEmcy, joint};
      return true;
    }
    if (id == d.heartbeat_id) {
      out = {FrameKind::kHeartbeat, joint};
      return true;
    }
    if (id == d.joint_sensor_id) {
      out = {FrameKind::kJointSensor, joint};
      return true;
    }
    if (id == d.sdo_request_id) {
      out = {FrameKind::kSdoRequest, joint};
      return true;
    }
    if (id == d.sdo_response_id) {
      out = {FrameKind::kSdoResponse, joint};
      return true;
    }
  }
  return false;
}

DecodeResult DriveProtocol::check(const CanFrame& in, FrameKind kind, std::uint8_t len,
                                  FrameType& type) const noexcept {
  if (in.extended || in.remote || in.error || in.fd) return DecodeResult::kUnsupported;
  if (!classify(in.id, type)) return DecodeResult::kUnknownId;
  if (type.kind != kind) return DecodeResult::kWrongKind;
  if (in.len != len) return DecodeResult::kBadLength;
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_command(const Command& cmd, std::uint8_t sequence, CanFrame& out) const noexcept {
  std::int16_t raw[kJointCount]{};
  std::uint8_t enable = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!to_raw16(cmd.joints[j].duty, kDutyScale, raw[j])) return EncodeResult::kOutOfRange;
    if (cmd.joints[j].enable) enable = static_cast<std::uint8_t>(enable | (1u << j));
  }
  start_frame(out, config_.command_id, kCommandLen);
  for (std::size_t j = 0; j < kJointCount; ++j) put_i16(&out.data[2 * j], raw[j]);
  out.data[6] = enable;
  out.data[7] = sequence;
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_command(const CanFrame& in, CommandMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kCommand, kCommandLen, type); r != DecodeResult::kOk) return r;
  CommandMessage m;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::int16_t raw = get_i16(&in.data[2 * j]);
    if (raw == kInvalidRaw16) return DecodeResult::kOutOfRange;
    m.command.joints[j].duty = static_cast<float>(raw / kDutyScale);
    m.command.joints[j].enable = (in.data[6] >> j) & 1u;
  }
  if (in.data[6] & ~kEnableMask) return DecodeResult::kReservedBits;
  m.sequence = in.data[7];
  out = m;
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_feedback(const FeedbackMessage& msg, CanFrame& out) const noexcept {
  std::int16_t current = 0;
  if (!to_raw16(msg.current_A, kCurrentScale_mA, current)) return EncodeResult::kOutOfRange;
  if ((msg.status & ~kAllStatusBits) || (msg.faults & ~kAllDriveFaults)) return EncodeResult::kOutOfRange;
  if (((msg.status & status::kFault) != 0) != (msg.faults != 0)) return EncodeResult::kOutOfRange;
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].feedback_id, kFeedbackLen);
  const auto counts = static_cast<std::uint32_t>(msg.encoder_counts);  // low 24 bits go on the wire
  out.data[0] = static_cast<std::uint8_t>(counts & 0xFFu);
  out.data[1] = static_cast<std::uint8_t>((counts >> 8) & 0xFFu);
  out.data[2] = static_cast<std::uint8_t>((counts >> 16) & 0xFFu);
  put_i16(&out.data[3], current);
  out.data[5] = static_cast<std::uint8_t>(msg.status);
  out.data[6] = static_cast<std::uint8_t>(msg.faults);
  out.data[7] = msg.sequence;
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_feedback(const CanFrame& in, FeedbackMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kFeedback, kFeedbackLen, type); r != DecodeResult::kOk) return r;
  const std::int16_t current = get_i16(&in.data[3]);
  if (current == kInvalidRaw16) return DecodeResult::kOutOfRange;
  const std::uint8_t st = in.data[5];
  const std::uint8_t faults = in.data[6];
  if ((st & ~kAllStatusBits) || (faults & ~kAllDriveFaults)) return DecodeResult::kReservedBits;
  // Faults are latched in the drive and flagged in status: one without the other is a bug.
  if (((st & status::kFault) != 0) != (faults != 0)) return DecodeResult::kInconsistent;
  FeedbackMessage m;
  m.joint = type.joint;
  m.encoder_counts =
      sign_extend_24(static_cast<std::uint32_t>(in.data[0] | (in.data[1] << 8) | (in.data[2] << 16)));
  m.current_A = static_cast<float>(current / kCurrentScale_mA);
  m.status = st;
  m.faults = faults;
  m.sequence = in.data[7];
  out = m;
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_emcy(const EmcyMessage& msg, CanFrame& out) const noexcept {
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount || (msg.faults & ~kAllDriveFaults)) return EncodeResult::kOutOfRange;
  if (((msg.error_register & error_register::kGeneric) != 0) != (msg.faults != 0)) return EncodeResult::kOutOfRange;
  if ((msg.error_code == emcy_code::kErrorReset) != (msg.faults == 0)) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].emcy_id, kEmcyLen);
  put_u16(&out.data[0], msg.error_code);
  out.data[2] = msg.error_register;
  out.data[3] = static_cast<std::uint8_t>(j);
  out.data[4] = static_cast<std::uint8_t>(msg.faults);
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_emcy(const CanFrame& in, EmcyMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kEmcy, kEmcyLen, type); r != DecodeResult::kOk) return r;
  if (in.data[3] >= kJointCount) return DecodeResult::kOutOfRange;
  if ((in.data[4] & ~kAllDriveFaults) || in.data[5] || in.data[6] || in.data[7]) return DecodeResult::kReservedBits;
  EmcyMessage m;
  m.joint = type.joint;
  m.error_code = get_u16(&in.data[0]);
  m.error_register = in.data[2];
  m.faults = in.data[4];
  // The joint byte repeats what the identifier says: a mismatch means a misconfigured drive.
  if (in.data[3] != static_cast<std::uint8_t>(type.joint)) return DecodeResult::kInconsistent;
  if (((m.error_register & error_register::kGeneric) != 0) != (m.faults != 0)) return DecodeResult::kInconsistent;
  if ((m.error_code == emcy_code::kErrorReset) != (m.faults == 0)) return DecodeResult::kInconsistent;
  out = m;
  return DecodeResult::kOk;
}

namespace {
bool valid_state(std::uint8_t s) noexcept {
  return s == static_cast<std::uint8_t>(NmtState::kBootUp) || s == static_cast<std::uint8_t>(NmtState::kStopped) ||
         s == static_cast<std::uint8_t>(NmtState::kOperational) ||
         s == static_cast<std::uint8_t>(NmtState::kPreOperational);
}
bool valid_nmt_command(std::uint8_t c) noexcept {
  switch (static_cast<NmtCommand>(c)) {
    case NmtCommand::kStart:
    case NmtCommand::kStop:
    case NmtCommand::kEnterPreOperational:
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication: return true;
  }
  return false;
}
}  // namespace

EncodeResult DriveProtocol::encode_heartbeat(const HeartbeatMessage& msg, CanFrame& out) const noexcept {
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount || !valid_state(static_cast<std::uint8_t>(msg.state))) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].heartbeat_id, kHeartbeatLen);
  out.data[0] = static_cast<std::uint8_t>(msg.state);
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_heartbeat(const CanFrame& in, HeartbeatMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kHeartbeat, kHeartbeatLen, type); r != DecodeResult::kOk) {
    return r;
  }
  if (!valid_state(in.data[0])) return DecodeResult::kOutOfRange;
  out.joint = type.joint;
  out.state = static_cast<NmtState>(in.data[0]);
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_joint_sensor(const JointSensorMessage& msg, CanFrame& out) const noexcept {
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount || msg.raw > kJointSensorRawMax) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].joint_sensor_id, kJointSensorLen);
  put_u16(&out.data[0], static_cast<std::uint16_t>(msg.raw | (msg.ok ? kJointSensorOkBit : 0u)));
  out.data[2] = msg.sequence;
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_joint_sensor(const CanFrame& in, JointSensorMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kJointSensor, kJointSensorLen, type); r != DecodeResult::kOk) {
    return r;
  }
  // Every 14-bit value is a valid angle: only the reserved bit can be wrong.
  const std::uint16_t word = get_u16(&in.data[0]);
  if (word & kJointSensorReservedBit) return DecodeResult::kReservedBits;
  out.joint = type.joint;
  out.raw = static_cast<std::uint16_t>(word & kJointSensorRawMax);
  out.ok = (word & kJointSensorOkBit) != 0;
  out.sequence = in.data[2];
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_nmt(const NmtMessage& msg, CanFrame& out) const noexcept {
  if (!valid_nmt_command(static_cast<std::uint8_t>(msg.command)) || msg.node_id > 127) {
    return EncodeResult::kOutOfRange;
  }
  start_frame(out, kNmtId, kNmtLen);
  out.data[0] = static_cast<std::uint8_t>(msg.command);
  out.data[1] = msg.node_id;
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_nmt(const CanFrame& in, NmtMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kNmt, kNmtLen, type); r != DecodeResult::kOk) return r;
  if (!valid_nmt_command(in.data[0]) || in.data[1] > 127) return DecodeResult::kOutOfRange;
  out.command = static_cast<NmtCommand>(in.data[0]);
  out.node_id = in.data[1];
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_sync(CanFrame& out) const noexcept {
  start_frame(out, config_.sync_id, kSyncLen);
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_sync(const CanFrame& in) const noexcept {
  FrameType type;
  return check(in, FrameKind::kSync, kSyncLen, type);
}

namespace {
void put_sdo(const SdoMessage& m, std::uint8_t* d) noexcept {
  d[0] = m.command;
  put_u16(&d[1], m.index);
  d[3] = m.sub_index;
  for (int i = 0; i < 4; ++i) d[4 + i] = static_cast<std::uint8_t>((m.data >> (8 * i)) & 0xFFu);
}
SdoMessage get_sdo(Joint j, const std::uint8_t* d) noexcept {
  SdoMessage m;
  m.joint = j;
  m.command = d[0];
  m.index = get_u16(&d[1]);
  m.sub_index = d[3];
  m.data = static_cast<std::uint32_t>(d[4]) | (static_cast<std::uint32_t>(d[5]) << 8) |
           (static_cast<std::uint32_t>(d[6]) << 16) | (static_cast<std::uint32_t>(d[7]) << 24);
  return m;
}
// CiA 301 server command specifiers (byte 0, bits 5-7): 0..6 are defined, 7 is not.
bool valid_response_command(std::uint8_t c) noexcept { return (c >> 5) != 7; }
}  // namespace

EncodeResult DriveProtocol::encode_sdo_request(const SdoMessage& msg, CanFrame& out) const noexcept {
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].sdo_request_id, kSdoLen);
  put_sdo(msg, out.data);
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_sdo_request(const CanFrame& in, SdoMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kSdoRequest, kSdoLen, type); r != DecodeResult::kOk) return r;
  // Every client command specifier is the server's to judge (it answers an abort): the
  // frame itself is valid.
  out = get_sdo(type.joint, in.data);
  return DecodeResult::kOk;
}

EncodeResult DriveProtocol::encode_sdo_response(const SdoMessage& msg, CanFrame& out) const noexcept {
  const auto j = static_cast<std::size_t>(msg.joint);
  if (j >= kJointCount || !valid_response_command(msg.command)) return EncodeResult::kOutOfRange;
  start_frame(out, config_.drives[j].sdo_response_id, kSdoLen);
  put_sdo(msg, out.data);
  return EncodeResult::kOk;
}

DecodeResult DriveProtocol::decode_sdo_response(const CanFrame& in, SdoMessage& out) const noexcept {
  FrameType type;
  if (const DecodeResult r = check(in, FrameKind::kSdoResponse, kSdoLen, type); r != DecodeResult::kOk) return r;
  if (!valid_response_command(in.data[0])) return DecodeResult::kOutOfRange;
  out = get_sdo(type.joint, in.data);
  return DecodeResult::kOk;
}

DecodeResult DriveProtocol::decode(const CanFrame& in, DecodedFrame& out) const noexcept {
  if (in.extended || in.remote || in.error || in.fd) return DecodeResult::kUnsupported;
  FrameType type;
  if (!classify(in.id, type)) return DecodeResult::kUnknownId;
  out.type = type;
  switch (type.kind) {
    case FrameKind::kNmt: return decode_nmt(in, out.nmt);
    case FrameKind::kSync: return decode_sync(in);
    case FrameKind::kCommand: return decode_command(in, out.command);
    case FrameKind::kFeedback: return decode_feedback(in, out.feedback);
    case FrameKind::kEmcy: return decode_emcy(in, out.emcy);
    case FrameKind::kHeartbeat: return decode_heartbeat(in, out.heartbeat);
    case FrameKind::kJointSensor: return decode_joint_sensor(in, out.joint_sensor);
    case FrameKind::kSdoRequest: return decode_sdo_request(in, out.sdo);
    case FrameKind::kSdoResponse: return decode_sdo_response(in, out.sdo);
  }
  return DecodeResult::kUnknownId;
}

DecodeResult DriveProtocol::decode(const CanFrame& in, DecodedFrame& out, DecodeStats& stats) const noexcept {
  const DecodeResult r = decode(in, out);
  stats.count(r);
  return r;
}

}  // namespace llrr::hal
