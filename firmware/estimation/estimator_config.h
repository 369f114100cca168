#pragma once
// Configuration of the joint estimator: encoder geometry, zero offsets, directions, the
// velocity observer and the torque constant. Plain data with defaults for the paper's robot
// (4096-count quadrature encoder on the motor, 19:1 gearbox, Km = 0.08 N m/A).
#include <array>
#include <cstdint>

#include "hal/types.h"

namespace llrr::sim::yaml {
class ConfigReader;
}

namespace llrr::firmware {

struct EstimatorConfig {
  // Quadrature counts per motor revolution (4 x lines), motor side.
  double counts_per_motor_rev = 4096.0;
  std::array<double, hal::kJointCount> gear_ratio{19.0, 19.0, 19.0};  // Kg, motor rev per joint rev
  // Raw counts at which the joint reads 0 rad (model angle); wrapped int32 arithmetic.
  std::array<std::int32_t, hal::kJointCount> zero_offset_counts{0, 0, 0};
  // +1 when positive counts mean positive model angle, -1 when the motor is mounted reversed.
  // Applies to angle, velocity, current and torque alike.
  std::array<int, hal::kJointCount> direction{1, 1, 1};
  // Natural frequency and damping of the 2nd-order tracking observer (see tracking_observer.h).
  double velocity_bandwidth_Hz = 50.0;
  double velocity_damping = 1.0;
  std::array<double, hal::kJointCount> torque_constant_Nm_A{0.08, 0.08, 0.08};  // Km, motor side
};

// Non-real-time: loads the `estimator:` section (keys as the field names; per-joint values as
// lists of three in hip, knee, ankle order). Throws llrr::sim::yaml::ConfigError.
void visit_estimator_config(llrr::sim::yaml::ConfigReader& reader, EstimatorConfig& config);

}  // namespace llrr::firmware
