// libFuzzer target: arbitrary frames through the codec. Besides "no crash, no sanitizer
// report" it checks one property: a frame the codec accepts re-encodes to the same bytes,
// so nothing the decoder lets through can mean two things.
// Input: id (4 bytes LE), flags (bit0 extended, bit1 remote, bit2 error, bit7 second
// config), len, then up to 8 data bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/can_protocol/drive_protocol.h"
#include "host_tools/candecode/frame_signals.h"

namespace {

using namespace llrr::hal;

CanConfig overridden_config() {
  CanConfig c;
  c.sync_enabled = true;
  c.command_id = 0x010;
  c.drives[0] = default_drive_bus(0x7F);
  c.drives[1].feedback_id = 0x7FF;
  c.drives[2].joint_sensor_id = 0x300;
  return c;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && std::memcmp(a.data, b.data, a.len) == 0;
}

void check_canonical(const DriveProtocol& p, const CanFrame& f, const DecodedFrame& d) {
  CanFrame again;
  EncodeResult r = EncodeResult::kOk;
  switch (d.type.kind) {
    case FrameKind::kNmt: r = p.encode_nmt(d.nmt, again); break;
    case FrameKind::kSync: r = p.encode_sync(again); break;
    case FrameKind::kCommand: r = p.encode_command(d.command.command, d.command.sequence, again); break;
    case FrameKind::kFeedback: r = p.encode_feedback(d.feedback, again); break;
    case FrameKind::kEmcy: r = p.encode_emcy(d.emcy, again); break;
    case FrameKind::kHeartbeat: r = p.encode_heartbeat(d.heartbeat, again); break;
    case FrameKind::kJointSensor: r = p.encode_joint_sensor(d.joint_sensor, again); break;
    case FrameKind::kSdoRequest: r = p.encode_sdo_request(d.sdo, again); break;
    case FrameKind::kSdoResponse: r = p.encode_sdo_response(d.sdo, again); break;
  }
  if (r != EncodeResult::kOk || !same(f, again)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const DriveProtocol kDefault{CanConfig{}};
  static const DriveProtocol kOverridden{overridden_config()};
  if (size < 6) return 0;
  CanFrame f;
  f.id = static_cast<std::uint32_t>(data[0] | (data[1] << 8) | (data[2] << 16)) |
         (static_cast<std::uint32_t>(data[3]) << 24);
  f.extended = data[4] & 1;
  f.remote = data[4] & 2;
  f.error = data[4] & 4;
  const DriveProtocol& p = (data[4] & 0x80) ? kOverridden : kDefault;
  f.len = data[5];  // deliberately unclamped: lengths above 8 must be rejected, not read
  const std::size_t n = size - 6 < kCanMaxLen ? size - 6 : kCanMaxLen;
  std::memcpy(f.data, data + 6, n);

  DecodedFrame d;
  DecodeStats stats;
  const DecodeResult r = p.decode(f, d, stats);
  if (stats.accepted() + stats.rejected() != 1) __builtin_trap();
  if (r == DecodeResult::kOk) {
    if (f.len > kCanMaxLen) __builtin_trap();
    check_canonical(p, f, d);
    const llrr::tools::SignalList s = llrr::tools::signals_of(d);
    if (s.count > s.items.size()) __builtin_trap();
  }
  // The typed decoders must agree with the generic one on acceptance.
  FeedbackMessage fb;
  CommandMessage cmd;
  EmcyMessage em;
  HeartbeatMessage hb;
  NmtMessage nmt;
  JointSensorMessage js;
  const bool ok = r == DecodeResult::kOk;
  const FrameKind k = d.type.kind;
  if ((p.decode_feedback(f, fb) == DecodeResult::kOk) != (ok && k == FrameKind::kFeedback)) __builtin_trap();
  if ((p.decode_command(f, cmd) == DecodeResult::kOk) != (ok && k == FrameKind::kCommand)) __builtin_trap();
  if ((p.decode_emcy(f, em) == DecodeResult::kOk) != (ok && k == FrameKind::kEmcy)) __builtin_trap();
  if ((p.decode_heartbeat(f, hb) == DecodeResult::kOk) != (ok && k == FrameKind::kHeartbeat)) __builtin_trap();
  if ((p.decode_nmt(f, nmt) == DecodeResult::kOk) != (ok && k == FrameKind::kNmt)) __builtin_trap();
  if ((p.decode_joint_sensor(f, js) == DecodeResult::kOk) != (ok && k == FrameKind::kJointSensor)) __builtin_trap();
  if ((p.decode_sync(f) == DecodeResult::kOk) != (ok && k == FrameKind::kSync)) __builtin_trap();
  SdoMessage sdo;
  if ((p.decode_sdo_request(f, sdo) == DecodeResult::kOk) != (ok && k == FrameKind::kSdoRequest)) __builtin_trap();
  if ((p.decode_sdo_response(f, sdo) == DecodeResult::kOk) != (ok && k == FrameKind::kSdoResponse)) __builtin_trap();
  if (f.error) (void)llrr::tools::error_frame_signals(f.id, f.data, f.len);
  return 0;
}
