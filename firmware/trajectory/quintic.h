#pragma once
// Quintic polynomial segments: the minimum-jerk move and its general form with arbitrary
// position/velocity/acceleration at both ends (used for soft stops from a moving state).
#include <array>

#include "firmware/trajectory/sample.h"

namespace llrr::firmware {

// Rest-to-rest minimum jerk over T: peak speed 1.875 |delta| / T at T/2, peak acceleration
// (10 / sqrt(3)) |delta| / T^2 at T (1/2 -+ sqrt(3)/6).
inline constexpr double kMinJerkPeakSpeedFactor = 1.875;
inline constexpr double kMinJerkPeakAccelFactor = 5.773502691896258;

// Duration of a rest-to-rest move whose MEAN speed is speed (the CPM convention).
double min_jerk_duration_for_mean_speed(double delta, double speed) noexcept;
// Duration of a rest-to-rest move whose PEAK speed is peak_speed.
double min_jerk_duration_for_peak_speed(double delta, double peak_speed) noexcept;

class Quintic {
 public:
  Quintic() = default;  // constant zero, zero duration

  static Quintic hold(double pos, double duration_s) noexcept;
  static Quintic min_jerk(double from, double to, double duration_s) noexcept;
  // Exact boundary conditions at 0 and duration_s. duration_s <= 0 gives a hold at `end`.
  static Quintic from_boundary(const Sample1& start, const Sample1& end, double duration_s) noexcept;

  // Real-time. tau is clamped to [0, duration]: before and after, the end states hold.
  Sample1 eval(double tau_s) const noexcept;
  double duration_s() const noexcept { return duration_s_; }
  const std::array<double, 6>& coefficients() const noexcept { return c_; }

 private:
  std::array<double, 6> c_{};  // pos(tau) = sum c_i tau^i
  Sample1 end_{};  // returned exactly from tau >= duration (no rounding residue in a hold)
  double duration_s_ = 0.0;
};

// Smooth 0 -> 1 blend over u in [0, 1] (the min-jerk shape), with d/du and d2/du2; clamped.
Sample1 min_jerk_blend(double u) noexcept;

}  // namespace llrr::firmware
