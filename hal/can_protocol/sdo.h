#pragma once
// The minimal CiA 301 SDO of the drive protocol (PROTOCOL.md "SDO"): expedited upload of a few
// read-only objects, an abort for anything else. The server half is what the drives (and
// llrr-drive-emu) answer; the client half is what the controller's start-up reads the
// drives' identity with. Pure functions on SdoMessage (messages.h): real-time safe, no state.
#include <cstdint>

#include "hal/can_protocol/messages.h"

namespace llrr::hal::sdo {

// Byte 0, CiA 301: client "initiate upload" (ccs 2); server "initiate upload" answer with
// e = 1, s = 1 and n = 4 - size (0x4F 1 byte, 0x4B 2, 0x47 3, 0x43 4); abort (cs 4).
inline constexpr std::uint8_t kUploadRequest = 0x40;
inline constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t expedited_upload_response(int bytes) noexcept {
  return static_cast<std::uint8_t>(0x43 | ((4 - bytes) << 2));
}

// CiA 301 abort codes (bytes 4-7 of an abort).
namespace abort_code {
inline constexpr std::uint32_t kTimeout = 0x05040000;          // SDO protocol timed out
inline constexpr std::uint32_t kBadCommand = 0x05040001;       // command specifier not valid or unknown
inline constexpr std::uint32_t kWriteReadOnly = 0x06010002;    // attempt to write a read-only object
inline constexpr std::uint32_t kNoObject = 0x06020000;         // object does not exist in the dictionary
inline constexpr std::uint32_t kNoSubIndex = 0x06090011;       // sub-index does not exist
inline constexpr std::uint32_t kGeneral = 0x08000000;          // general error
}  // namespace abort_code
const char* abort_text(std::uint32_t code) noexcept;

// The objects a drive serves (all read-only here).
inline constexpr std::uint16_t kDeviceType = 0x1000;       // U32
inline constexpr std::uint16_t kErrorRegister = 0x1001;    // U8
inline constexpr std::uint16_t kHeartbeatProducer = 0x1017;  // U16, ms
inline constexpr std::uint16_t kIdentity = 0x1018;         // sub 0 U8 = 4; 1 vendor, 2 product, 3 revision, 4 serial (U32)

struct ServerObjects {
  std::uint32_t device_type = 0;
  std::uint8_t error_register = 0;
  std::uint16_t heartbeat_producer_ms = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};

// The server's answer to `request` (from the same drive, `joint` kept): an expedited upload
// of the object, or an abort: kNoObject for another index, kNoSubIndex for a sub-index the
// object lacks, kWriteReadOnly for a download (ccs 1) to one of the objects above, kBadCommand
// for any other command specifier (segmented and block transfers are not served).
SdoMessage serve(const SdoMessage& request, const ServerObjects& objects) noexcept;

// The client's request for an expedited upload of index:sub.
SdoMessage upload_request(Joint joint, std::uint16_t index, std::uint8_t sub_index) noexcept;

enum class UploadResult : std::uint8_t {
  kValue,     // `value` holds the object (little-endian, `bytes` of it)
  kAborted,   // the server aborted: `value` holds the abort code
  kOther,     // an answer for another index/sub-index, or not one to an upload: not ours
  kMalformed, // an upload answer for this object that is not expedited with its size
};
// Reads `response` as the answer to an upload of index:sub.
UploadResult read_upload_response(const SdoMessage& response, std::uint16_t index, std::uint8_t sub_index,
                                  std::uint32_t& value, int& bytes) noexcept;

}  // namespace llrr::hal::sdo
