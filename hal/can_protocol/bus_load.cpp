#include "hal/can_protocol/bus_load.h"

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

BusLoad worst_case_bus_load(const CanConfig& c, double rate_hz, double bitrate_bps) noexcept {
  BusLoad load;
  const double drives = static_cast<double>(kJointCount);
  const double cycle_s = 1.0 / rate_hz;
  add(load, "command", 8, 1.0);
  if (c.sync_enabled) add(load, "sync", 0, 1.0);
  add(load, "feedback", 8, drives);
  add(load, "heartbeat", 1, drives * cycle_s / (c.heartbeat_period_ms * 1e-3));
  add(load, "emcy", 8, drives * cycle_s / (c.emcy_inhibit_ms * 1e-3));
  load.load_percent = 100.0 * load.bits_per_cycle * rate_hz / bitrate_bps;
  return load;
}

}  // namespace llrr::hal
