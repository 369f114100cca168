#pragma once
// The joint-side absolute sensors as the firmware reads them: raw reading -> model angle.
// raw = zero_offset_counts + direction * round(q * 2^bits / 2pi), wrapped to [0, 2^bits)
// (the sensor's own 0..2^bits-1 per joint revolution). The inverse is unambiguous within one
// revolution: the angle is taken in the window [window_centre - pi, window_centre + pi),
// centred on the joint's hard range, so every angle the joint can reach (hard range plus the
// end stops, far less than a turn) has exactly one reading. Real-time safe, header-only.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "hal/angle_counts.h"
#include "hal/types.h"

namespace llrr::firmware {

struct JointSensorJoint {
  int bits = 14;
  std::int32_t zero_offset_counts = 0;  // raw reading at model angle 0
  int direction = 1;                    // +1: raw increases with +q
  double window_centre_rad = 0.0;       // the middle of the joint's hard range
  // Largest |joint-sensor angle - motor-derived angle| that is still plausible (board file:
  // backlash + sensor resolution + motor-encoder quantisation, firmware/README.md).
  double tolerance_rad = 0.0;
};

struct JointSensorGeometry {
  bool present = false;  // false: the board has no joint sensors
  std::array<JointSensorJoint, hal::kJointCount> joints{};
  // No fresh, ok sample for this long (after referencing) is a lost sensor.
  hal::TimeNs lost_timeout_ns = 20'000'000;
};

// Model angle (rad) of a raw reading. Real-time.
inline double joint_sensor_angle_rad(const JointSensorJoint& g, std::uint16_t raw) noexcept {
  const std::int64_t n = std::int64_t{1} << g.bits;
  const double rad_per_count = hal::rad_per_count(static_cast<double>(n));
  const std::int64_t delta = static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(g.zero_offset_counts);
  double q = static_cast<double>(g.direction) * static_cast<double>(delta) * rad_per_count;
  // Into [centre - pi, centre + pi): one revolution around the hard range.
  const double turns = std::floor((q - g.window_centre_rad + std::numbers::pi) / (2.0 * std::numbers::pi));
  q -= turns * 2.0 * std::numbers::pi;
  return q;
}

// The raw reading of model angle q (nearest count, wrapped), as the sensor would give it.
// For tests and for checking a board's zero offsets; real-time safe.
inline std::uint16_t joint_sensor_raw(const JointSensorJoint& g, double q_rad) noexcept {
  const std::int64_t n = std::int64_t{1} << g.bits;
  const auto c = static_cast<std::int64_t>(std::llround(q_rad * hal::counts_per_rad(static_cast<double>(n))));
  std::int64_t raw = (static_cast<std::int64_t>(g.zero_offset_counts) + g.direction * c) % n;
  if (raw < 0) raw += n;
  return static_cast<std::uint16_t>(raw);
}

// One count of the sensor, rad.
inline double joint_sensor_resolution_rad(const JointSensorJoint& g) noexcept {
  return hal::rad_per_count(hal::joint_sensor_counts_per_rev(g.bits));
}

}  // namespace llrr::firmware
