#pragma once
// Decoded forms of every frame of the drive protocol (see PROTOCOL.md), and the result
// codes of the codec. Plain data, fixed size: safe on the real-time path.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/types.h"

namespace llrr::hal {

// Stable numbers: they index DecodeStats and appear in logs.
enum class DecodeResult : std::uint8_t {
  kOk = 0,
  kUnknownId = 1,       // no frame of this protocol has that identifier
  kBadLength = 2,       // payload length differs from the frame's fixed DLC
  kOutOfRange = 3,      // a field holds a value outside its documented range
  kReservedBits = 4,    // a reserved bit or byte is not zero
  kInconsistent = 5,    // fields contradict each other (fault flag vs fault bits, EMCY joint)
  kUnsupported = 6,     // extended, remote, CAN FD or error frame: never part of this protocol
  kWrongKind = 7,       // a valid frame, but not the kind the caller asked to decode
};
inline constexpr std::size_t kDecodeResultCount = 8;
const char* to_string(DecodeResult r) noexcept;

enum class EncodeResult : std::uint8_t {
  kOk = 0,
  kOutOfRange = 1,  // non-finite or out-of-range physical value: nothing was written
};

enum class FrameKind : std::uint8_t {
  kNmt,
  kSync,
  kCommand,
  kFeedback,
  kEmcy,
  kHeartbeat,
  kJointSensor,
  kSdoRequest,   // controller (SDO client) -> one drive's SDO server
  kSdoResponse,  // that drive's answer
};

// What an identifier means under a given configuration; `joint` only for per-drive kinds.
struct FrameType {
  FrameKind kind = FrameKind::kNmt;
  Joint joint = Joint::kHip;
};

// Controller -> all drives, once per cycle.
struct CommandMessage {
  Command command{};
  std::uint8_t sequence = 0;
};

// Drive -> controller, once per cycle, in answer to a command.
struct FeedbackMessage {
  Joint joint = Joint::kHip;
  // Motor-side counts as sent on the wire: the low 24 bits of the drive's int32 counter,
  // sign-extended. Use extend_encoder_counts() to follow the full int32 count.
  std::int32_t encoder_counts = 0;
  float current_A = 0.0f;
  std::uint16_t status = 0;  // status::*
  std::uint16_t faults = 0;  // drive_fault::*
  std::uint8_t sequence = 0; // sequence of the command this sample answers
};

// Drive -> controller, right after the feedback of the commands its schedule selects
// (joint_sensor_due()): the joint-side absolute sensor, sampled when that command arrived.
struct JointSensorMessage {
  Joint joint = Joint::kHip;
  std::uint16_t raw = 0;     // 0 .. 2^14 - 1 per joint revolution (kJointSensorWireBits)
  bool ok = false;           // the sensor reports a valid reading
  std::uint8_t sequence = 0; // sequence of the command at whose reception it was sampled
};

// CiA 301 NMT command specifiers.
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
struct NmtMessage {
  NmtCommand command = NmtCommand::kStop;
  std::uint8_t node_id = 0;  // 0 = every node
};

// CiA 301 heartbeat states.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
struct HeartbeatMessage {
  Joint joint = Joint::kHip;
  NmtState state = NmtState::kBootUp;
};

// CiA 301 EMCY: error code, error register, then our manufacturer-specific bytes.
struct EmcyMessage {
  Joint joint = Joint::kHip;
  std::uint16_t error_code = 0;     // emcy_code::*; 0 = error reset (all faults cleared)
  std::uint8_t error_register = 0;  // object 1001h bits, see emcy_codes.h
  std::uint16_t faults = 0;         // drive_fault::* latched when the EMCY was sent
};

// A CiA 301 SDO frame (8 bytes), either direction, as it is on the wire: the codec checks only
// the length (and, for responses, that the command specifier is one CiA 301 defines);
// sdo.h interprets it. Byte 0 `command`, bytes 1-2 `index`, byte 3 `sub_index`, bytes 4-7
// `data`, all little-endian.
struct SdoMessage {
  Joint joint = Joint::kHip;  // the drive addressed (request) or answering (response)
  std::uint8_t command = 0;
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint32_t data = 0;
};

// Any frame, decoded; `type.kind` says which member is valid.
struct DecodedFrame {
  FrameType type{};
  NmtMessage nmt{};
  CommandMessage command{};
  FeedbackMessage feedback{};
  EmcyMessage emcy{};
  HeartbeatMessage heartbeat{};
  JointSensorMessage joint_sensor{};
  SdoMessage sdo{};
};

// Frames seen, by DecodeResult. Rejected frames are counted here and never used.
struct DecodeStats {
  std::array<std::uint64_t, kDecodeResultCount> by_result{};

  void count(DecodeResult r) noexcept { ++by_result[static_cast<std::size_t>(r)]; }
  std::uint64_t accepted() const noexcept { return by_result[0]; }
  std::uint64_t rejected() const noexcept {
    std::uint64_t n = 0;
    for (std::size_t i = 1; i < kDecodeResultCount; ++i) n += by_result[i];
    return n;
  }
  std::uint64_t of(DecodeResult r) const noexcept { return by_result[static_cast<std::size_t>(r)]; }
};

}  // namespace llrr::hal
