#pragma once
// How the plant backend turns the simulated state into what a real drive would report:
// quantised motor-side encoder counts and a current sensor of finite resolution with
// optional deterministic noise. Pure functions and a tiny PRNG: allocation-free, real-time safe.
#include <cstdint>

namespace llrr::hal::plant {

// Encoder geometry of one joint, exactly as the board file gives it.
struct EncoderModel {
  std::int64_t counts_per_motor_rev = 4096;  // quadrature counts per motor revolution (x4)
  double gear_ratio = 19.0;                  // motor revolutions per joint revolution
  std::int32_t zero_offset_counts = 0;       // raw count when the model angle is 0
  int direction = 1;                         // +1 or -1: counts increase with +q or -q
};

// counts = zero + direction * round(q * Kg * cpr / 2pi), wrapped to int32 as a 32-bit
// hardware counter would (two's complement).
std::int32_t encoder_counts(const EncoderModel& e, double q_rad) noexcept;
// The inverse, for a count that has not wrapped; used by tests and the backend's own checks.
double encoder_angle_rad(const EncoderModel& e, std::int32_t counts) noexcept;

// Joint-side absolute sensor of `bits` bits (1..16): raw = zero_offset_counts + direction *
// round(angle * 2^bits / 2pi), wrapped to [0, 2^bits). `angle_rad` is what the sensor sees:
// the joint angle plus its mounting error, any fault offset and noise.
std::uint16_t joint_sensor_raw(int bits, std::int32_t zero_offset_counts, int direction, double angle_rad) noexcept;

// Rounds to the sensor's resolution (resolution_A <= 0: no quantisation).
float quantize_current(double i_A, double resolution_A) noexcept;

// SplitMix64 + Box-Muller: seeded, deterministic, cheap; the same seed gives the same run.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed = 1) noexcept : state_(seed) {}
  double uniform01() noexcept;  // (0, 1]
  double gaussian() noexcept;   // N(0, 1)

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace llrr::hal::plant
