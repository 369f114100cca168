#pragma once
// The one frame type the drive protocol codec sees. Deliberately not <linux/can.h>: the
// codec must build and be tested on any host; the SocketCAN backend converts.
#include <cstdint>

namespace llrr::hal {

inline constexpr std::uint8_t kCanMaxLen = 8;
inline constexpr std::uint32_t kCanStandardIdMax = 0x7FF;

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit identifier (29-bit when extended), flags stripped
  std::uint8_t len = 0;  // payload bytes; anything above 8 is malformed
  std::uint8_t data[kCanMaxLen]{};
  bool extended = false;  // 29-bit identifier: never used by this protocol
  bool remote = false;    // RTR: never used by this protocol (CiA 301 discourages RTR)
  bool error = false;     // a controller error frame, not a bus message
  bool fd = false;        // a CAN FD frame: never used by this protocol
};

}  // namespace llrr::hal
