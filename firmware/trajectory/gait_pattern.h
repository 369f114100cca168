#pragma once
// A gait-like multi-joint cycle: one periodic C2 curve per joint (anatomical angles, rad, over
// the cycle phase), every angle multiplied by an amplitude scale. The multiplier fades in from
// 0 over the first period and out to 0 over the last one (min-jerk blend), so the pattern
// starts and ends at rest at the anatomical neutral pose and stays C2 throughout.
// Timeline: [fade-in period][`cycles` full periods][fade-out period], then a hold at neutral.
#include <array>

#include "firmware/trajectory/periodic_spline.h"

namespace llrr::firmware {

class GaitPattern {
 public:
  GaitPattern() = default;
  GaitPattern(const std::array<PeriodicSpline, 3>& curves, double period_s, int cycles,
              double amplitude_scale) noexcept;

  // Real-time. Anatomical angles (same units as the curves) and their time derivatives.
  Sample3 eval(double t_s) const noexcept;
  double duration_s() const noexcept { return period_s_ * (cycles_ + 2); }
  double period_s() const noexcept { return period_s_; }
  int cycles() const noexcept { return cycles_; }

 private:
  std::array<PeriodicSpline, 3> curves_{};
  double period_s_ = 1.0;
  int cycles_ = 0;
  double scale_ = 1.0;
};

}  // namespace llrr::firmware
