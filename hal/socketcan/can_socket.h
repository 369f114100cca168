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

// What one error frame says, by class (linux/can/error.h decoded; see classify_error_frame()).
struct CanErrorInfo {
  bool bus_off = false;           // CAN_ERR_BUSOFF
  bool no_ack = false;            // CAN_ERR_ACK: nobody acknowledged a frame we sent
  bool lost_arbitration = false;  // CAN_ERR_LOSTARB: another node won arbitration (normal)
  bool restarted = false;         // CAN_ERR_RESTARTED: the interface left bus-off
  bool warning = false;           // CAN_ERR_CRTL with RX/TX_WARNING
  bool passive = false;           // CAN_ERR_CRTL with RX/TX_PASSIVE
  bool back_to_active = false;    // CAN_ERR_CRTL with CAN_ERR_CRTL_ACTIVE
  bool controller_other = false;  // CAN_ERR_CRTL otherwise (RX/TX overflow...)
  bool protocol = false;          // CAN_ERR_PROT
  bool transceiver = false;       // CAN_ERR_TRX
  bool tx_timeout = false;        // CAN_ERR_TX_TIMEOUT
  bool bus_error_only = false;    // CAN_ERR_BUSERROR with no other class
  bool has_counters = false;      // CAN_ERR_CNT: tx/rx_error_count are valid
  std::uint8_t tx_error_count = 0;
  std::uint8_t rx_error_count = 0;
};

// A classic CAN 2.0 frame as it crosses this wrapper (no OS types in the interface).
struct RawCanFrame {
  std::uint32_t id = 0;  // 11-bit (or 29-bit with kExtended) identifier, flags stripped
  std::uint8_t len = 0;
  std::uint8_t data[8]{};
  bool extended = false;
  bool remote = false;
  bool error = false;          // an error frame: id holds the CAN_ERR_* class bits
  bool fd = false;             // a CAN FD frame (data holds its first 8 bytes at most)
  TimeNs rx_time_ns = 0;       // kernel receive timestamp (CLOCK_REALTIME), 0 if unknown
  CanErrorInfo err{};          // error frames only: their classes
};

// Real-time, pure: the classes of one error frame as the kernel delivers it (can_id with
// CAN_ERR_FLAG, data[] as linux/can/error.h lays it out). Needs no socket: unit-testable.
CanErrorInfo classify_error_frame(const can_frame& f) noexcept;

struct CanSocketStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_would_block = 0;  // EAGAIN / ENOBUFS on send (socket buffer or qdisc full)
  std::uint64_t tx_sndbuf_full = 0;  // ... of which EAGAIN: the socket's SO_SNDBUF is full
  std::uint64_t tx_queue_full = 0;   // ... of which ENOBUFS: the interface's queue dropped it
  std::uint64_t tx_errors = 0;       // other send errors
  std::uint64_t rx_errors = 0;
  std::uint64_t rx_overflows = 0;    // frames the kernel dropped (SO_RXQ_OVFL)
  std::uint64_t error_frames = 0;
  std::uint64_t rx_fd = 0;           // CAN FD frames received (only with accept_foreign_formats)
};

struct CanSocketOptions {
  int rcvbuf_bytes = 1 << 20;
  // SO_SNDBUF; 0 leaves the system default. Small, so that the socket itself refuses frames
  // (EAGAIN) once a few are waiting, instead of queueing stale commands.
  int sndbuf_bytes = 0;
  // Also deliver 29-bit and RTR frames of any id, and CAN FD frames on the filtered ids, so
  // that the caller can count what the protocol never uses instead of never seeing it.
  bool accept_foreign_formats = false;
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
  bool open(const std::string& iface, std::span<const std::uint32_t> rx_ids, const CanSocketOptions& options);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  // Real-time, never blocks: queues one frame. kWouldBlock when the socket's send buffer
  // is full (EAGAIN) or the interface's queue discipline dropped the frame (ENOBUFS): the
  // frame is NOT queued; the caller drops or retries it.
  CanIo send(const RawCanFrame& frame) noexcept;
  // Real-time, never blocks: takes one received frame if there is one.
  CanIo receive(RawCanFrame& frame) noexcept;
  // Real-time: waits (wall clock) at most timeout_ns (<= 0: just polls) for a frame to
  // become readable. Returns false on timeout, signal or a closed socket.
  bool wait_readable(TimeNs timeout_ns) noexcept;
  // Not for the real-time path: POLLOUT only reports room in the socket's send buffer,
  // never in the interface's queue (ENOBUFS), so a retry loop on it can spin. Tools use it
  // with their own deadline.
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
