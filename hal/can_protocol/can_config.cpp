#include "hal/can_protocol/can_config.h"

#include <filesystem>

#include "sim/yaml/config_reader.h"

namespace llrr::hal {
namespace {

using sim::yaml::ConfigError;
using sim::yaml::ConfigReader;

// CAN ids are the one place hexadecimal is meant (0x200, as in the DBC and candump).
void read_id(ConfigReader& r, const char* key, std::uint32_t& id) { r.integer_or_hex(key, id, 0, kCanStandardIdMax); }

}  // namespace

const char* check_can_ids(const CanConfig& c) noexcept {
  std::array<std::uint32_t, 2 + 6 * kJointCount + 1> ids{};
  std::size_t n = 0;
  ids[n++] = kNmtId;
  ids[n++] = c.command_id;
  if (c.sync_enabled) ids[n++] = c.sync_id;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const DriveBusConfig& d = c.drives[j];
    if (d.node_id < 1 || d.node_id > 127) return "node ids must lie in [1, 127]";
    for (std::size_t k = 0; k < j; ++k) {
      if (c.drives[k].node_id == d.node_id) return "node ids must be unique";
    }
    ids[n++] = d.feedback_id;
    ids[n++] = d.emcy_id;
    ids[n++] = d.heartbeat_id;
    ids[n++] = d.joint_sensor_id;
    ids[n++] = d.sdo_request_id;
    ids[n++] = d.sdo_response_id;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (ids[i] > kCanStandardIdMax) return "CAN ids must be 11-bit (<= 0x7FF)";
    for (std::size_t k = 0; k < i; ++k) {
      if (ids[k] == ids[i]) return "CAN ids must be unique (NMT 0x000 included)";
    }
  }
  return nullptr;
}

void visit_can_config(ConfigReader& r, CanConfig& c) {
  r.integer("bitrate_bps", c.bitrate_bps, 10'000, 1'000'000);
  read_id(r, "command_id", c.command_id);
  ConfigReader sync = r.child("sync");
  sync.boolean("enabled", c.sync_enabled);
  read_id(sync, "id", c.sync_id);
  sync.finish();
  r.integer("heartbeat_period_ms", c.heartbeat_period_ms, 1, 65535);
  r.integer("heartbeat_consumer_ms", c.heartbeat_consumer_ms, 0, 65535);
  if (c.heartbeat_consumer_ms != 0 && c.heartbeat_consumer_ms <= c.heartbeat_period_ms) {
    r.fail("heartbeat_consumer_ms", std::to_string(c.heartbeat_consumer_ms),
           "0 (off) or more than heartbeat_period_ms = " + std::to_string(c.heartbeat_period_ms) + " ms");
  }
  r.integer("emcy_inhibit_ms", c.emcy_inhibit_ms, 1, 6553);
  r.integer("feedback_timeout_cycles", c.feedback_timeout_cycles, 1, 100);
  r.integer("command_timeout_ms", c.command_timeout_ms, 1, 1000);
  ConfigReader joint_sensor = r.child("joint_sensor");
  joint_sensor.integer("period_cycles", c.joint_sensor_period_cycles, kJointSensorPeriodMin, kJointSensorPeriodMax);
  joint_sensor.finish();

  ConfigReader drives = r.child("drives");
  for (std::size_t j = 0; j < kJointCount; ++j) {
    ConfigReader d = drives.child(kJointNames[j]);
    int node = c.drives[j].node_id;
    d.integer("node_id", node, 1, 127);
    // Ids follow the node id unless the board overrides them one by one.
    DriveBusConfig bus = default_drive_bus(static_cast<std::uint8_t>(node));
    read_id(d, "feedback_id", bus.feedback_id);
    read_id(d, "emcy_id", bus.emcy_id);
    read_id(d, "heartbeat_id", bus.heartbeat_id);
    read_id(d, "joint_sensor_id", bus.joint_sensor_id);
    read_id(d, "sdo_request_id", bus.sdo_request_id);
    read_id(d, "sdo_response_id", bus.sdo_response_id);
    d.finish();
    c.drives[j] = bus;
  }
  drives.finish();
  r.finish();
  if (const char* why = check_can_ids(c)) {
    throw ConfigError(r.where("drives") + ": " + why);
  }
}

CanConfig load_can_config(const std::string& path) {
  ConfigReader r = ConfigReader::load_file(path);
  CanConfig c;
  visit_can_config(r, c);
  return c;
}

std::string resolve_can_config_path(const std::string& path) {
  ConfigReader r = ConfigReader::load_file(path);
  if (!r.has("backend")) return path;
  std::string can;
  r.child("backend").required_child("socketcan").required_text("can", can);
  const std::filesystem::path p(can);
  if (p.is_absolute()) return can;
  return (std::filesystem::path(path).parent_path() / p).string();
}

}  // namespace llrr::hal
