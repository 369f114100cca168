#pragma once
// The one definition of counts per radian, for every position sensor of the project: the
// motor-side encoders seen at the joint (counts per motor revolution times the gear ratio per
// joint revolution) and the joint-side absolute sensors (2^bits per revolution). The plant
// backend, the drive emulator, the firmware and the tests all convert through these.
// constexpr, allocation-free: real-time safe.
#include <cstdint>
#include <numbers>

namespace llrr::hal {

// Counts per radian of a sensor that counts `counts_per_rev` per revolution of what it measures.
constexpr double counts_per_rad(double counts_per_rev) noexcept { return counts_per_rev / (2.0 * std::numbers::pi); }
// Radians per count of the same sensor (its resolution).
constexpr double rad_per_count(double counts_per_rev) noexcept { return 2.0 * std::numbers::pi / counts_per_rev; }

// A motor-side encoder's counts per joint revolution: `counts_per_motor_rev` (quadrature, x4)
// times the gear ratio (motor revolutions per joint revolution).
constexpr double encoder_counts_per_joint_rev(double counts_per_motor_rev, double gear_ratio) noexcept {
  return counts_per_motor_rev * gear_ratio;
}
// Encoder counts per joint radian.
constexpr double encoder_counts_per_joint_rad(double counts_per_motor_rev, double gear_ratio) noexcept {
  return counts_per_rad(encoder_counts_per_joint_rev(counts_per_motor_rev, gear_ratio));
}
// Joint radians per encoder count.
constexpr double encoder_rad_per_count(double counts_per_motor_rev, double gear_ratio) noexcept {
  return rad_per_count(encoder_counts_per_joint_rev(counts_per_motor_rev, gear_ratio));
}

// A joint-side absolute sensor of `bits` bits: 2^bits counts per joint revolution.
constexpr double joint_sensor_counts_per_rev(int bits) noexcept {
  return static_cast<double>(std::int64_t{1} << bits);
}

}  // namespace llrr::hal
