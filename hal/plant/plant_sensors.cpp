#include "hal/plant/plant_sensors.h"

#include <cmath>
#include <numbers>

#include "hal/angle_counts.h"
namespace llrr::hal::plant {

std::int32_t encoder_counts(const EncoderModel& e, double q_rad) noexcept {
  const double per_rad = encoder_counts_per_joint_rad(static_cast<double>(e.counts_per_motor_rev), e.gear_ratio);
  const auto steps = static_cast<std::int64_t>(std::llround(q_rad * per_rad));
  // Unsigned arithmetic wraps modulo 2^32 like the drive's counter; the cast back is
  // two's complement (well defined since C++20).
  const auto raw = static_cast<std::uint32_t>(e.zero_offset_counts) +
                   static_cast<std::uint32_t>(e.direction) * static_cast<std::uint32_t>(steps);
  return static_cast<std::int32_t>(raw);
}

double encoder_angle_rad(const EncoderModel& e, std::int32_t counts) noexcept {
  const double per_rad = encoder_counts_per_joint_rad(static_cast<double>(e.counts_per_motor_rev), e.gear_ratio);
  const auto rel = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts) -
                                             static_cast<std::uint32_t>(e.zero_offset_counts));
  return static_cast<double>(e.direction) * static_cast<double>(rel) / per_rad;
}

std::uint16_t joint_sensor_raw(int bits, std::int32_t zero_offset_counts, int direction, double angle_rad) noexcept {
  const std::int64_t n = std::int64_t{1} << bits;
  const std::int64_t steps = std::llround(angle_rad * counts_per_rad(static_cast<double>(n)));
  const std::int64_t v = (static_cast<std::int64_t>(zero_offset_counts) + direction * steps) % n;
  return static_cast<std::uint16_t>(v < 0 ? v + n : v);
}

float quantize_current(double i_A, double resolution_A) noexcept {
  if (!(resolution_A > 0.0)) return static_cast<float>(i_A);
  return static_cast<float>(std::round(i_A / resolution_A) * resolution_A);
}

double NoiseSource::uniform01() noexcept {
  state_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  // 53 random bits -> (0, 1]; never 0 so log() below stays finite.
  return (static_cast<double>(z >> 11) + 1.0) * 0x1.0p-53;
}

double NoiseSource::gaussian() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform01()));
  const double a = 2.0 * std::numbers::pi * uniform01();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

}  // namespace llrr::hal::plant
