#include "hal/socketcan/socketcan_config.h"

#include <cmath>
#include <filesystem>

#include <net/if.h>

#include "sim/yaml/config_reader.h"

namespace llrr::hal {

SocketcanConfig load_socketcan_config(sim::yaml::ConfigReader& r, double rate_hz) {
  SocketcanConfig c;
  c.rate_hz = rate_hz;
  r.required_text("iface", c.iface);
  if (c.iface.empty() || c.iface.size() >= IFNAMSIZ) {
    r.fail("iface", c.iface, "a network interface name of 1.." + std::to_string(IFNAMSIZ - 1) + " characters");
  }
  std::string can;
  r.required_text("can", can);
  std::filesystem::path p(can);
  if (p.is_relative()) p = std::filesystem::path(r.file()).parent_path() / p;
  c.can_file = p.lexically_normal().string();
  try {
    c.can = load_can_config(c.can_file);
  } catch (const sim::yaml::ConfigError& e) {
    throw sim::yaml::ConfigError(r.where("can") + ": bus description '" + c.can_file + "' refused: " + e.what());
  }
  const double period_ms = 1e3 / rate_hz;
  double wait_ms = 0.5 * period_ms;
  r.number("feedback_wait_ms", wait_ms, 0.0, 1000.0, "ms");
  c.feedback_wait_ns = static_cast<TimeNs>(std::llround(wait_ms * 1e6));
  double start_ms = static_cast<double>(c.start_timeout_ns) * 1e-6;
  r.number("start_timeout_ms", start_ms, 10.0, 60000.0, "ms");
  c.start_timeout_ns = static_cast<TimeNs>(std::llround(start_ms * 1e6));
  double sdo_ms = static_cast<double>(c.sdo_timeout_ns) * 1e-6;
  r.number("sdo_timeout_ms", sdo_ms, 1.0, 10000.0, "ms");
  c.sdo_timeout_ns = static_cast<TimeNs>(std::llround(sdo_ms * 1e6));
  r.integer("sndbuf_bytes", c.sndbuf_bytes, 1024, 1 << 20);
  r.integer("rcvbuf_bytes", c.rcvbuf_bytes, 4096, 1 << 28);
  r.finish();
  return c;
}

}  // namespace llrr::hal
