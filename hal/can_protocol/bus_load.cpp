#include "hal/can_protocol/bus_load.h"

#include "hal/can_protocol/drive_protocol.h"
#include "hal/can_protocol/sequence.h"

namespace llrr::hal {
namespace {

void add(BusLoad& load, const char* name, int payload_bytes, double frames_per_cycle) noexcept {
  BusLoadItem& item = load.items[load.item_count++];
  item.name = name;
  item.payload_bytes = payload_bytes;
  item.frame_bits = worst_case_frame_bits(payload_bytes);
  item.frames_per_cycle = frames_per_cycle;
  item.bits_per_cycle = item.frame_bits * frames_per_cycle;
  load.bits_per_cycle += item.bits_per_cycle;
}

}  // namespace

double joint_sensor_frames_per_cycle(const CanConfig& c) noexcept {
  int frames = 0;
  for (int s = 0; s < 256; ++s) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (joint_sensor_due(static_cast<std::uint8_t>(s), c.joint_sensor_period_cycles, j)) ++frames;
    }
  }
  return frames / 256.0;
}

BusLoad worst_case_bus_load(const CanConfig& c, double rate_hz, double bitrate_bps) noexcept {
  BusLoad load;
  const double drives = static_cast<double>(kJointCount);
  const double cycle_s = 1.0 / rate_hz;
  add(load, "command", kCommandLen, 1.0);
  if (c.sync_enabled) add(load, "sync", kSyncLen, 1.0);
  add(load, "feedback", kFeedbackLen, drives);
  add(load, "joint_sensor", kJointSensorLen, joint_sensor_frames_per_cycle(c));
  add(load, "heartbeat", kHeartbeatLen, drives * cycle_s / (c.heartbeat_period_ms * 1e-3));
  add(load, "emcy", kEmcyLen, drives * cycle_s / (c.emcy_inhibit_ms * 1e-3));
  load.load_percent = 100.0 * load.bits_per_cycle * rate_hz / bitrate_bps;
  return load;
}

}  // namespace llrr::hal
