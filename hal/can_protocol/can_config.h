#pragma once
// Bus configuration of the drive protocol, as the board's can.yaml states it. Plain struct
// with in-class defaults (the CiA 301 predefined connection set for nodes 1..3); loaded and
// range-checked by one visitor. Not real-time: loading allocates and throws.
#include <array>
#include <cstdint>
#include <string>

#include "hal/can_protocol/can_frame.h"
#include "hal/types.h"

namespace llrr::sim::yaml {
class ConfigReader;
}

namespace llrr::hal {

// CiA 301 function codes: COB-ID = function code + node id.
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncDefaultId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kTpdo2Base = 0x280;
inline constexpr std::uint32_t kHeartbeatBase = 0x700;
inline constexpr std::uint32_t kSdoResponseBase = 0x580;  // SDO server -> client (drive -> controller)
inline constexpr std::uint32_t kSdoRequestBase = 0x600;   // SDO client -> server (controller -> drive)

struct DriveBusConfig {
  std::uint8_t node_id = 0;
  std::uint32_t feedback_id = 0;   // default kTpdo1Base + node_id
  std::uint32_t emcy_id = 0;       // default kEmcyBase + node_id
  std::uint32_t heartbeat_id = 0;  // default kHeartbeatBase + node_id
  std::uint32_t joint_sensor_id = 0;  // default kTpdo2Base + node_id
  std::uint32_t sdo_request_id = 0;   // default kSdoRequestBase + node_id (controller -> drive)
  std::uint32_t sdo_response_id = 0;  // default kSdoResponseBase + node_id (drive -> controller)
};

constexpr DriveBusConfig default_drive_bus(std::uint8_t node_id) noexcept {
  return {node_id,
          kTpdo1Base + node_id,
          kEmcyBase + node_id,
          kHeartbeatBase + node_id,
          kTpdo2Base + node_id,
          kSdoRequestBase + node_id,
          kSdoResponseBase + node_id};
}

// joint_sensor.period_cycles: below kJointCount some joint would never be due; above 256
// (the sequence's period) nothing changes any more.
inline constexpr int kJointSensorPeriodMin = static_cast<int>(kJointCount);
inline constexpr int kJointSensorPeriodMax = 256;

struct CanConfig {
  std::int64_t bitrate_bps = 1'000'000;
  // One broadcast command for all drives; RPDO1 of "node 0", which no node can own.
  std::uint32_t command_id = kRpdo1Base;
  bool sync_enabled = false;  // the command frame already acts as SYNC
  std::uint32_t sync_id = kSyncDefaultId;
  int heartbeat_period_ms = 100;     // drive heartbeat producer time (1017h)
  // Controller: heartbeat consumer time (1016h-style, one for all drives): a drive whose last
  // heartbeat is older than this is lost, even if it still answers commands. 0: off. Must
  // exceed heartbeat_period_ms; 2.5 periods tolerate one lost heartbeat and scheduling.
  int heartbeat_consumer_ms = 250;
  // Min. time between two EMCYs of one drive (1015h). EMCY is informative (the fault bits
  // are in every feedback), so a long inhibit costs no reaction time and saves bus load.
  int emcy_inhibit_ms = 100;
  int feedback_timeout_cycles = 3;   // controller: cycles without fresh feedback -> fault
  int command_timeout_ms = 5;        // drive: time without a valid command -> bridge off
  // Joint j sends its joint-sensor frame after answering a command whose sequence s has
  // s % joint_sensor_period_cycles == j (joint_sensor_due()): 200 Hz per joint at 1 kHz.
  int joint_sensor_period_cycles = 5;
  std::array<DriveBusConfig, kJointCount> drives{default_drive_bus(1), default_drive_bus(2),
                                                 default_drive_bus(3)};
};

// The one visitor: reads `r` into `c` (absent keys keep their defaults), range-checks every
// value, checks node ids and CAN ids are unique, and rejects unknown keys.
// Throws sim::yaml::ConfigError naming file, key, value and the allowed range.
void visit_can_config(sim::yaml::ConfigReader& r, CanConfig& c);
CanConfig load_can_config(const std::string& path);

// Accepts a can.yaml or a board.yaml; for a board.yaml, follows backend.socketcan.can
// (relative to the board file). Returns the can.yaml path. Throws ConfigError.
std::string resolve_can_config_path(const std::string& path);

// The same checks visit_can_config makes on ids, for configs built in code. Returns
// nullptr when valid, else a static description of the first problem.
const char* check_can_ids(const CanConfig& c) noexcept;

}  // namespace llrr::hal
