#pragma once
// Settings of the SocketCAN backend: the board file's backend.socketcan section plus the
// bus description it points to (can.yaml). Plain struct with defaults, loaded and
// range-checked by one visitor. Not real-time: loading allocates and throws.
//
//   backend:
//     type: socketcan
//     socketcan:
//       iface: vcan0              # CAN network interface
//       can: can.yaml             # bus description, relative to the board file
//       feedback_wait_ms: 0.5     # read(): longest wait for the last command's answers
//       start_timeout_ms: 1000    # start(): longest wait for each handshake step
//       sdo_timeout_ms: 100       # start(): longest wait for each SDO answer (identity)
//       sndbuf_bytes: 4096        # SO_SNDBUF: small, so a full TX path refuses frames at once
#include <string>

#include "hal/can_protocol/can_config.h"
#include "hal/types.h"

namespace llrr::sim::yaml {
class ConfigReader;
}

namespace llrr::hal {

struct SocketcanConfig {
  std::string iface = "vcan0";
  std::string can_file;  // resolved path of can.yaml ("" = CanConfig defaults, for tests)
  CanConfig can{};
  double rate_hz = 1000.0;  // the loop's rate: the command period the drives answer at
  // read() waits at most this long (wall clock) for the answers to the last command. On the
  // monotonic clock it must leave room for the cycle's compute time; default half a period.
  TimeNs feedback_wait_ns = 500'000;
  TimeNs start_timeout_ns = 1'000'000'000;
  // start() reads each drive's identity by SDO (4 expedited uploads per drive, one at a
  // time); each answer is awaited at most this long.
  TimeNs sdo_timeout_ns = 100'000'000;
  // SO_SNDBUF as requested (the kernel doubles it and enforces its minimum, ~4.6 kB):
  // a handful of frames, so a bus that does not drain refuses the next command (dropped
  // and counted) instead of queueing commands that would arrive late.
  int sndbuf_bytes = 4096;
  int rcvbuf_bytes = 1 << 20;
  // A fresh sample's time is its frame's kernel arrival moved onto the loop's clock (true),
  // or the `now` of the read (false). Not a board key: llrr-firmware sets it from the clock
  // the session runs on (true only on the monotonic clock, where the loop's clock is wall
  // time; in virtual time a wall-clock age means nothing to the virtual stale timeout).
  bool arrival_times = true;
};

// The visitor: reads backend.socketcan (`r`; its file() is the board file, against which a
// relative `can` resolves), loads can.yaml, and calls r.finish(). `rate_hz` is the board's
// loop.rate_hz. Throws sim::yaml::ConfigError naming file, key, value and range.
SocketcanConfig load_socketcan_config(sim::yaml::ConfigReader& r, double rate_hz);

}  // namespace llrr::hal
