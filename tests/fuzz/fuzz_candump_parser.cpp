// libFuzzer target: arbitrary text through the candump -L line parser, and every record it
// accepts through the codec, as llrr-candecode does.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "hal/can_protocol/drive_protocol.h"
#include "host_tools/candecode/candump_line.h"
#include "host_tools/candecode/frame_signals.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::hal::DriveProtocol kProtocol{llrr::hal::CanConfig{}};
  std::string_view text(reinterpret_cast<const char*>(data), size);
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);

    llrr::tools::CandumpRecord r;
    const char* why = nullptr;
    const llrr::tools::LineKind kind = llrr::tools::parse_candump_line(line, r, why);
    if (kind == llrr::tools::LineKind::kMalformed && why == nullptr) __builtin_trap();
    if (kind != llrr::tools::LineKind::kRecord) continue;
    if (r.len > 64 || std::memchr(r.iface, '\0', sizeof r.iface) == nullptr || r.nanoseconds >= 1000000000u) {
      __builtin_trap();
    }
    llrr::hal::CanFrame f;
    if (!llrr::tools::to_can_frame(r, f)) continue;
    if (f.len > llrr::hal::kCanMaxLen) __builtin_trap();
    if (f.error) {
      (void)llrr::tools::error_frame_signals(r.id, r.data, r.len);
      continue;
    }
    llrr::hal::DecodedFrame d;
    if (kProtocol.decode(f, d) == llrr::hal::DecodeResult::kOk) (void)llrr::tools::signals_of(d);
  }
  return 0;
}
