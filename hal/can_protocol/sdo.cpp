#include "hal/can_protocol/sdo.h"

namespace llrr::hal::sdo {
namespace {

SdoMessage answer(const SdoMessage& request, std::uint8_t command, std::uint32_t data) noexcept {
  SdoMessage m = request;
  m.command = command;
  m.data = data;
  return m;
}
SdoMessage abort(const SdoMessage& request, std::uint32_t code) noexcept { return answer(request, kAbort, code); }
SdoMessage value(const SdoMessage& request, std::uint32_t v, int bytes) noexcept {
  const std::uint32_t mask = bytes >= 4 ? 0xFFFFFFFFu : ((1u << (8 * bytes)) - 1u);
  return answer(request, expedited_upload_response(bytes), v & mask);
}

}  // namespace

const char* abort_text(std::uint32_t code) noexcept {
  switch (code) {
    case abort_code::kTimeout: return "SDO protocol timed out";
    case abort_code::kBadCommand: return "command specifier not valid or unknown";
    case abort_code::kWriteReadOnly: return "attempt to write a read-only object";
    case abort_code::kNoObject: return "object does not exist in the object dictionary";
    case abort_code::kNoSubIndex: return "sub-index does not exist";
    case abort_code::kGeneral: return "general error";
    default: return "abort";
  }
}

SdoMessage serve(const SdoMessage& r, const ServerObjects& o) noexcept {
  const int ccs = r.command >> 5;
  const bool known = r.index == kDeviceType || r.index == kErrorRegister || r.index == kHeartbeatProducer ||
                     r.index == kIdentity;
  if (ccs == 1) return abort(r, known ? abort_code::kWriteReadOnly : abort_code::kNoObject);  // download
  if (ccs != 2) return abort(r, abort_code::kBadCommand);
  switch (r.index) {
    case kDeviceType: return r.sub_index == 0 ? value(r, o.device_type, 4) : abort(r, abort_code::kNoSubIndex);
    case kErrorRegister: return r.sub_index == 0 ? value(r, o.error_register, 1) : abort(r, abort_code::kNoSubIndex);
    case kHeartbeatProducer:
      return r.sub_index == 0 ? value(r, o.heartbeat_producer_ms, 2) : abort(r, abort_code::kNoSubIndex);
    case kIdentity:
      switch (r.sub_index) {
        case 0: return value(r, 4, 1);
        case 1: return value(r, o.vendor_id, 4);
        case 2: return value(r, o.product_code, 4);
        case 3: return value(r, o.revision, 4);
        case 4: return value(r, o.serial, 4);
        default: return abort(r, abort_code::kNoSubIndex);
      }
    default: return abort(r, abort_code::kNoObject);
  }
}

SdoMessage upload_request(Joint joint, std::uint16_t index, std::uint8_t sub_index) noexcept {
  SdoMessage m;
  m.joint = joint;
  m.command = kUploadRequest;
  m.index = index;
  m.sub_index = sub_index;
  return m;
}

UploadResult read_upload_response(const SdoMessage& r, std::uint16_t index, std::uint8_t sub_index,
                                  std::uint32_t& value_out, int& bytes) noexcept {
  if (r.index != index || r.sub_index != sub_index) return UploadResult::kOther;
  if (r.command == kAbort) {
    value_out = r.data;
    return UploadResult::kAborted;
  }
  if ((r.command >> 5) != 2) return UploadResult::kOther;
  // Expedited (e, bit 1) with the size indicated (s, bit 0): n (bits 2-3) bytes unused.
  if ((r.command & 0x03) != 0x03 || (r.command & 0x10) != 0) return UploadResult::kMalformed;
  bytes = 4 - ((r.command >> 2) & 0x03);
  value_out = bytes >= 4 ? r.data : (r.data & ((1u << (8 * bytes)) - 1u));
  return UploadResult::kValue;
}

}  // namespace llrr::hal::sdo
