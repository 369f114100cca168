#pragma once
// Worst-case bus load of the drive protocol (the calculation behind llrr-canload).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_protocol/can_config.h"

namespace llrr::hal {

// Worst-case length in bits of a CAN 2.0A data frame with `payload_bytes` bytes, including
// stuff bits and the 3-bit interframe space (Davis, Burns, Bril, Lukkien 2007, eq. 1):
// 47 fixed bits (SOF..EOF + IFS) + 8n data bits + floor((34 + 8n - 1) / 4) stuff bits,
// where 34 + 8n are the bits from SOF to the end of the CRC that are subject to stuffing.
constexpr int worst_case_frame_bits(int payload_bytes) noexcept {
  return 47 + 8 * payload_bytes + (34 + 8 * payload_bytes - 1) / 4;
}

struct BusLoadItem {
  const char* name = "";        // frame class, as in PROTOCOL.md
  int payload_bytes = 0;
  int frame_bits = 0;           // worst_case_frame_bits(payload_bytes)
  double frames_per_cycle = 0;  // periodic frames, or the most a sporadic one can occur
  double bits_per_cycle = 0;
};

struct BusLoad {
  std::array<BusLoadItem, 6> items{};
  std::size_t item_count = 0;
  double bits_per_cycle = 0;
  double load_percent = 0;
};

// Everything that may be on the bus in one control cycle at `rate_hz` in OPERATIONAL:
// the command (+ SYNC when enabled), the three feedbacks, the joint-sensor frames averaged
// over their 256-command schedule, heartbeats amortised over their period, and EMCYs at
// the most their inhibit time allows. NMT and SDO frames are not counted: they are sent only
// before the first and after the last command of a session.
BusLoad worst_case_bus_load(const CanConfig& c, double rate_hz, double bitrate_bps) noexcept;

// Joint-sensor frames per command, over the schedule's period of 256 sequences
// (joint_sensor_due()): 154 / 256 for the default period of 5.
double joint_sensor_frames_per_cycle(const CanConfig& c) noexcept;

inline constexpr double kBusLoadBudgetPercent = 60.0;

}  // namespace llrr::hal
