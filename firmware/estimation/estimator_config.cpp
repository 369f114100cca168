#include "firmware/estimation/estimator_config.h"

#include <cmath>
#include <string>

#include "sim/yaml/config_reader.h"

namespace llrr::firmware {

void visit_estimator_config(llrr::sim::yaml::ConfigReader& r, EstimatorConfig& c) {
  r.number("counts_per_motor_rev", c.counts_per_motor_rev, 1.0, 1.0e7, "counts");
  r.numbers("gear_ratio", c.gear_ratio, 1.0, 1000.0);
  std::array<double, hal::kJointCount> offsets{};
  std::array<double, hal::kJointCount> dirs{};
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    offsets[j] = c.zero_offset_counts[j];
    dirs[j] = c.direction[j];
  }
  r.numbers("zero_offset_counts", offsets, -2147483648.0, 2147483647.0, "counts");
  r.numbers("direction", dirs, -1.0, 1.0);
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (offsets[j] != std::floor(offsets[j])) {
      r.fail("zero_offset_counts", std::to_string(offsets[j]), "must be an integer count");
    }
    if (dirs[j] != 1.0 && dirs[j] != -1.0) r.fail("direction", std::to_string(dirs[j]), "must be +1 or -1");
    c.zero_offset_counts[j] = static_cast<std::int32_t>(offsets[j]);
    c.direction[j] = static_cast<int>(dirs[j]);
  }
  // The discrete loop (zeta = 1) loses stability near 125 Hz at 1 kHz: keep a margin.
  r.number("velocity_bandwidth_Hz", c.velocity_bandwidth_Hz, 1.0, 100.0, "Hz");
  r.number("velocity_damping", c.velocity_damping, 0.5, 2.0);
  r.numbers("torque_constant_Nm_A", c.torque_constant_Nm_A, 1e-4, 10.0, "N m/A");
  r.finish();
}

}  // namespace llrr::firmware
