#pragma once
// A rate-limited set-point in [0, 100] %: the guidance level of the impedance controller.
// A therapist's slider (or a script) may jump; the robot's stiffness must not, or the patient
// feels a kick. Header-only, real-time safe.
#include <algorithm>
#include <cmath>

namespace llrr::firmware {

class GuidanceRamp {
 public:
  GuidanceRamp(double initial_percent, double rate_percent_s) noexcept
      : rate_percent_s_(rate_percent_s > 0.0 ? rate_percent_s : 0.0) {
    set_target(initial_percent);
    value_percent_ = target_percent_;
  }
  // Real-time. Non-finite requests are ignored (the previous target stays).
  void set_target(double percent) noexcept {
    if (std::isfinite(percent)) target_percent_ = std::clamp(percent, 0.0, 100.0);
  }
  // Real-time: moves the value at most rate * dt towards the target.
  double step(double dt_s) noexcept {
    const double max_step = rate_percent_s_ * dt_s;
    value_percent_ += std::clamp(target_percent_ - value_percent_, -max_step, max_step);
    return value_percent_;
  }
  void jump_to_target() noexcept { value_percent_ = target_percent_; }
  double value_percent() const noexcept { return value_percent_; }
  double target_percent() const noexcept { return target_percent_; }
  double rate_percent_s() const noexcept { return rate_percent_s_; }

 private:
  double rate_percent_s_;
  double target_percent_ = 0.0;
  double value_percent_ = 0.0;
};

}  // namespace llrr::firmware
