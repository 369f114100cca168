#pragma once
// The LLRR drive protocol codec (PROTOCOL.md): pure functions from messages to CAN frames
// and back. Real-time safe: no allocation, no exceptions, no state but the constant config.
// Every decode checks identifier, length, reserved bits and ranges; a frame that fails any
// check is rejected with its reason and must not be used.
#include "hal/can_protocol/can_config.h"
#include "hal/can_protocol/can_frame.h"
#include "hal/can_protocol/messages.h"

namespace llrr::hal {

inline constexpr std::uint8_t kCommandLen = 8;
inline constexpr std::uint8_t kFeedbackLen = 8;
inline constexpr std::uint8_t kEmcyLen = 8;
inline constexpr std::uint8_t kHeartbeatLen = 1;
inline constexpr std::uint8_t kNmtLen = 2;
inline constexpr std::uint8_t kSyncLen = 0;
inline constexpr std::uint8_t kJointSensorLen = 3;
inline constexpr std::uint8_t kSdoLen = 8;

// The joint-sensor frame carries 14-bit readings; a board whose sensors have more bits
// cannot be carried and must be refused where the board is loaded.
inline constexpr int kJointSensorWireBits = 14;
inline constexpr std::uint16_t kJointSensorRawMax = (1u << kJointSensorWireBits) - 1;

inline constexpr double kDutyScale = 32767.0;     // raw = duty * 32767; raw -32768 is invalid
inline constexpr double kCurrentScale_mA = 1000.0; // raw = current_A * 1000; raw -32768 is invalid

// DBC message name: COMMAND, SYNC, NMT, FEEDBACK_<JOINT>, EMCY_<JOINT>, HEARTBEAT_<JOINT>,
// JOINT_SENSOR_<JOINT>, SDO_REQUEST_<JOINT>, SDO_RESPONSE_<JOINT>.
const char* frame_name(FrameType t) noexcept;

class DriveProtocol {
 public:
  // `config` must pass check_can_ids() (visit_can_config guarantees it).
  explicit DriveProtocol(const CanConfig& config) noexcept : config_(config) {}
  const CanConfig& config() const noexcept { return config_; }

  // Real-time. What `id` (11-bit, no flags) means here; false when no frame has it.
  bool classify(std::uint32_t id, FrameType& out) const noexcept;

  // Controller side (real-time).
  EncodeResult encode_command(const Command& cmd, std::uint8_t sequence, CanFrame& out) const noexcept;
  DecodeResult decode_feedback(const CanFrame& in, FeedbackMessage& out) const noexcept;
  DecodeResult decode_emcy(const CanFrame& in, EmcyMessage& out) const noexcept;
  DecodeResult decode_heartbeat(const CanFrame& in, HeartbeatMessage& out) const noexcept;
  DecodeResult decode_joint_sensor(const CanFrame& in, JointSensorMessage& out) const noexcept;
  EncodeResult encode_nmt(const NmtMessage& msg, CanFrame& out) const noexcept;
  EncodeResult encode_sync(CanFrame& out) const noexcept;
  EncodeResult encode_sdo_request(const SdoMessage& msg, CanFrame& out) const noexcept;
  DecodeResult decode_sdo_response(const CanFrame& in, SdoMessage& out) const noexcept;

  // Drive side (the drive emulator, tests).
  DecodeResult decode_command(const CanFrame& in, CommandMessage& out) const noexcept;
  EncodeResult encode_feedback(const FeedbackMessage& msg, CanFrame& out) const noexcept;
  EncodeResult encode_emcy(const EmcyMessage& msg, CanFrame& out) const noexcept;
  EncodeResult encode_heartbeat(const HeartbeatMessage& msg, CanFrame& out) const noexcept;
  // kOutOfRange (nothing written) when raw > kJointSensorRawMax.
  EncodeResult encode_joint_sensor(const JointSensorMessage& msg, CanFrame& out) const noexcept;
  DecodeResult decode_nmt(const CanFrame& in, NmtMessage& out) const noexcept;
  DecodeResult decode_sync(const CanFrame& in) const noexcept;
  DecodeResult decode_sdo_request(const CanFrame& in, SdoMessage& out) const noexcept;
  // kOutOfRange (nothing written) for a command specifier CiA 301 does not define (scs 7).
  EncodeResult encode_sdo_response(const SdoMessage& msg, CanFrame& out) const noexcept;

  // Any frame of the protocol (logs, tools, fuzzing). `out.type` tells which member is set.
  DecodeResult decode(const CanFrame& in, DecodedFrame& out) const noexcept;
  // The same, counting the result (accepted or the reason for rejection) in `stats`.
  DecodeResult decode(const CanFrame& in, DecodedFrame& out, DecodeStats& stats) const noexcept;

 private:
  DecodeResult check(const CanFrame& in, FrameKind kind, std::uint8_t len, FrameType& type) const noexcept;

  CanConfig config_;
};

}  // namespace llrr::hal
