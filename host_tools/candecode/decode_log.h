#pragma once
// llrr-candecode's work, apart from its command line: decode a candump -L log with the
// codec, print each frame (text or JSON lines), report malformed lines by number. Host only.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>

#include "hal/can_protocol/drive_protocol.h"

namespace llrr::tools {

struct DecodeLogSummary {
  std::uint64_t frames = 0;  // records read (decoded or not)
  std::map<std::string, std::uint64_t> decoded_by_frame;  // DBC frame name -> count
  std::map<std::string, std::uint64_t> undecodable_by_reason;
  std::uint64_t undecodable = 0;
  std::uint64_t malformed_lines = 0;
};

// A candump -L line is at most ~4.2 kB (a CAN XL frame of 2048 data bytes); a longer line
// is malformed, reported without being kept.
inline constexpr std::size_t kMaxLineBytes = 8192;

// Prints one line (text) or one JSON object (json, ASCII: invalid UTF-8 becomes \ufffd) per
// frame to `out`, and every malformed line as "SOURCE:LINE: malformed: WHY" to `err`.
DecodeLogSummary decode_log(std::istream& in, const std::string& source, const hal::DriveProtocol& protocol,
                            bool json, std::ostream& out, std::ostream& err);

void print_summary(const DecodeLogSummary& s, std::ostream& err);

}  // namespace llrr::tools
