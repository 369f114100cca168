#pragma once
// One record per control cycle: what the controller saw, wanted and did. Plain data, copied
// through the SPSC ring; the CSV columns are generated from it (telemetry_csv.h).
#include <array>
#include <cstdint>

#include "hal/types.h"

namespace llrr::firmware {

struct TelemetryRecord {
  double t_s = 0.0;            // loop time since the session started
  std::uint8_t state = 0;      // SafetyState
  bool overrun = false;        // this cycle ended after the next one was due
  std::uint32_t compute_ns = 0;
  std::array<double, hal::kJointCount> q_ref_rad{};
  std::array<double, hal::kJointCount> qd_ref_rad_s{};
  std::array<double, hal::kJointCount> q_rad{};      // estimated
  std::array<double, hal::kJointCount> qd_rad_s{};   // estimated
  std::array<float, hal::kJointCount> current_A{};   // measured
  std::array<double, hal::kJointCount> voltage_V{};  // commanded (model sign), after the supervisor
  std::array<float, hal::kJointCount> duty{};        // sent to the drive (drive sign)
  std::array<std::uint16_t, hal::kJointCount> drive_status{};
  std::array<std::uint16_t, hal::kJointCount> drive_faults{};
  // The joint sensors' angles as the firmware converts them (model angles; the last ok
  // sample, held between samples; NaN when the board has none or none arrived yet).
  std::array<double, hal::kJointCount> q_joint_rad{};
  std::uint32_t fault_bits = 0;  // firmware faults latched so far (fault_bit() of each code)
};

}  // namespace llrr::firmware
