#pragma once
// A thin, non-blocking CAN_RAW socket: the only place that includes <linux/can.h>.
// Shared by the SocketCAN backend (firmware side) and llrr-drive-emu (host side).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "hal/types.h"

struct can_frame;

namespace llrr::hal {

// A classic CAN 2.0 frame as it crosses this wrapper (no OS types in the interface).
struct RawCanFrame {
  std::uint32_t id = 0;  // 11-bit (or 29-bit with kExtended) identifier, flags stripped
  std::uint8_t len = 0;
  std::uint8_t data[8]{};
  bool extended = false;
  bool remote = false;
  bool error = false;          // an error frame: id holds the CAN_ERR_* class bits
  TimeNs rx_time_ns = 0;       // kernel receive timestamp (CLOCK_REALTIME), 0 if unknown
};

struct CanSocketStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_would_block = 0;  // EAGAIN / ENOBUFS on send (queue full)
  std::uint64_t tx_errors = 0;       // other send errors
  std::uint64_t rx_errors = 0;
  std::uint64_t rx_overflows = 0;    // frames the kernel dropped (SO_RXQ_OVFL)
  std::uint64_t error_frames = 0;
};

// Result of a send or receive, in the ArduPilot manner: negative error, 0 nothing, 1 done.
enum class CanIo : std::int8_t { kError = -1, kWouldBlock = 0, kDone = 1 };

class CanSocket {
 public:
  CanSocket() = default;
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Not real-time. Opens a CAN_RAW socket bound to `iface`, non-blocking, with receive
  // filters for `rx_ids` (exact 11-bit matches; empty = everything), error frames enabled
  // for bus-off, error-passive, controller problems, lost arbitration and restarts, kernel
  // receive timestamps, and a large receive buffer (vcan has no flow control).
  // Returns false with a message in error().
  bool open(const std::string& iface, std::span<const std::uint32_t> rx_ids, int rcvbuf_bytes = 1 << 20);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  // Real-time, never blocks: queues one frame. kWouldBlock when the TX queue is full
  // (EAGAIN/ENOBUFS): the caller decides to retry within its cycle or give up.
  CanIo send(const RawCanFrame& frame) noexcept;
  // Real-time, never blocks: takes one received frame if there is one.
  CanIo receive(RawCanFrame& frame) noexcept;
  // Real-time: waits (wall clock) at most timeout_ns (<= 0: just polls) for a frame to
  // become readable. Returns false on timeout, signal or a closed socket.
  bool wait_readable(TimeNs timeout_ns) noexcept;
  // Real-time: the same for room in the TX queue (after a kWouldBlock send).
  bool wait_writable(TimeNs timeout_ns) noexcept;

  const CanSocketStats& stats() const noexcept { return stats_; }
  const char* error() const noexcept { return error_.c_str(); }
  int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
  CanSocketStats stats_{};
  std::uint32_t last_drop_count_ = 0;
  std::string error_;
};

}  // namespace llrr::hal
