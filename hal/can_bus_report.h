#pragma once
// What a CAN backend tells the session record about its bus (summary.json's `can` block).
// Plain numbers, no OS types: the controller and the session code see only this, through
// RobotHardware::can_report(). Not real-time (read after stop()).
#include <array>
#include <cstdint>

namespace llrr::hal {

// The controller's CAN error state (ISO 11898-1 fault confinement), as error frames report it.
enum class CanBusState : std::uint8_t { kActive = 0, kWarning = 1, kPassive = 2, kBusOff = 3 };
inline const char* can_bus_state_name(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::kActive: return "error-active";
    case CanBusState::kWarning: return "error-warning";
    case CanBusState::kPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

// What the backend's stop() achieved (summary.json `can.shutdown`): stop() cannot fail the
// session any more, but it must not give up silently either.
struct CanShutdownReport {
  bool ran = false;                   // the backend was started, so stop() ran its sequence
  int disable_commands = 0;           // disabled zero-duty commands sent (at most 3)
  std::uint8_t unconfirmed_mask = 0;  // bit j: joint j's last answer missing or still enabled
  bool nmt_stop_sent = false;
};

// One drive's identity, read by SDO at start-up (object 1018h sub 1..4, CiA 301).
struct DriveIdentity {
  bool read = false;  // all four sub-indices answered
  std::uint8_t node_id = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};

struct CanBusReport {
  // Frames the codec rejected, by DecodeResult (index 0 = accepted). Frames in a format the
  // protocol never uses (29-bit, RTR, CAN FD) are kUnsupported; their formats also below.
  std::array<std::uint64_t, 8> decode{};
  std::uint64_t rx_extended = 0;  // 29-bit frames received
  std::uint64_t rx_remote = 0;    // RTR frames received
  std::uint64_t rx_fd = 0;        // CAN FD frames received
  // Error frames, by class (one frame may carry several classes).
  std::uint64_t error_frames = 0;
  std::uint64_t err_bus_off = 0;
  std::uint64_t err_no_ack = 0;
  std::uint64_t err_lost_arbitration = 0;  // not an error: another node won; counted only
  std::uint64_t err_warning = 0;           // entered error-warning (TEC or REC >= 96)
  std::uint64_t err_passive = 0;           // entered error-passive (TEC or REC >= 128)
  std::uint64_t err_protocol = 0;          // protocol violations (stuff, form, bit, CRC...)
  std::uint64_t err_controller = 0;        // controller problems other than the state (overflows)
  std::uint64_t err_transceiver = 0;
  std::uint64_t err_tx_timeout = 0;
  std::uint64_t err_restarted = 0;         // the interface restarted after bus-off
  std::uint64_t err_other = 0;             // bus-error class without detail
  std::uint8_t max_tx_error_count = 0;     // highest TEC / REC reported by error frames
  std::uint8_t max_rx_error_count = 0;
  std::uint64_t bus_state_changes = 0;
  CanBusState bus_state = CanBusState::kActive;      // at the end of the session
  CanBusState worst_bus_state = CanBusState::kActive;
  std::uint64_t rx_overflows = 0;  // frames the kernel dropped before we read them
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_drops = 0;      // frames dropped because the TX queue was full (not retried)
  std::uint64_t tx_retries = 0;    // always 0: a full queue is never retried (kept for the schema)
  std::uint64_t tx_errors = 0;     // send errors other than a full queue
  // Command sent -> last of its three answers received, for commands all three answered.
  std::uint64_t round_trips = 0;
  double round_trip_p50_us = 0.0;
  double round_trip_p99_us = 0.0;
  double round_trip_max_us = 0.0;
  CanShutdownReport shutdown{};
  std::array<DriveIdentity, 3> drives{};  // hip, knee, ankle
};

}  // namespace llrr::hal
