#pragma once
// Parser for one line of a can-utils `candump -L` log:
//   (1700000000.123456) vcan0 181#0102030405060708
// with remote (123#R, 123#R8), CAN FD (123##<flags><data>), CAN XL (###), 29-bit ids
// (8 hex digits) and error frames (8 digits with CAN_ERR_FLAG 0x20000000 set).
// No allocation, no exceptions: it is fuzzed, and a bad line must only ever be reported.
#include <cstdint>
#include <string_view>

#include "hal/can_protocol/can_frame.h"

namespace llrr::tools {

enum class CandumpFormat : std::uint8_t { kClassic, kRemote, kFd, kXl, kError };

struct CandumpRecord {
  std::int64_t seconds = 0;
  std::uint32_t nanoseconds = 0;
  char iface[16]{};  // IFNAMSIZ, NUL-terminated
  CandumpFormat format = CandumpFormat::kClassic;
  std::uint32_t id = 0;     // identifier without flags; for error frames the CAN_ERR_* class bits
  bool extended = false;    // printed with 8 hex digits (29-bit), not an error frame
  std::uint8_t len = 0;     // payload bytes (remote: the requested length)
  std::uint8_t data[64]{};  // CAN FD frames carry up to 64 bytes

  double time_s() const noexcept { return static_cast<double>(seconds) + nanoseconds * 1e-9; }
};

enum class LineKind : std::uint8_t { kRecord, kBlank, kMalformed };

// `why` is set to a static description when the line is malformed.
LineKind parse_candump_line(std::string_view line, CandumpRecord& out, const char*& why) noexcept;

// Classic data, remote and error records as the codec's frame; false for FD and XL.
bool to_can_frame(const CandumpRecord& r, hal::CanFrame& out) noexcept;

}  // namespace llrr::tools
