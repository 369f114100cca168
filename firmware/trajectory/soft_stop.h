#pragma once
// Soft stop: from any reference state (pos, vel, acc) to rest, continuous in position,
// velocity and acceleration. With the end position left free, the minimum-jerk solution is a
// quartic (fifth-derivative zero at the end) that travels vel T / 2 + acc T^2 / 12.
#include <array>

#include "firmware/trajectory/quintic.h"

namespace llrr::firmware {

struct SoftStopSettings {
  // Peak deceleration aimed for, from the velocity at the stop (the quartic peaks at 1.5 v / T).
  double deceleration_rad_s2 = 20.0;
  double min_duration_s = 0.25;
};

class SoftStop {
 public:
  SoftStop() = default;
  // Real-time (no allocation): all joints stop together, in the time the fastest one needs.
  static SoftStop from_state(const Sample3& at, const SoftStopSettings& settings) noexcept;
  // The longest stop these settings produce from speeds up to max_speed_rad_s (a bound).
  static double max_duration_s(double max_speed_rad_s, const SoftStopSettings& settings) noexcept;

  // Real-time. tau since the stop began, clamped to [0, duration]; afterwards a hold at rest.
  Sample3 eval(double tau_s) const noexcept;
  double duration_s() const noexcept { return duration_s_; }
  Vec3 end_pos() const noexcept { return eval(duration_s_).pos; }

 private:
  std::array<Quintic, 3> joint_{};
  double duration_s_ = 0.0;
};

}  // namespace llrr::firmware
