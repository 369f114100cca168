#pragma once
// The patient's scripted voluntary effort on one joint (+ = +q direction), the sum of
//   - a torque over time: piecewise linear through (time_s, torque_Nm) points, held at the
//     first value before the first point and at the last after the last (equal consecutive
//     times make a step);
//   - a torque over the exercise phase: a periodic piecewise-linear curve through
//     (phase, torque_Nm) points with its own period and start time (the plant never reads
//     the firmware's phase: the script keeps its own clock); zero before its start;
//   - a velocity-proportional part assist_gain * qd, saturated at +-assist_torque_max
//     (positive gain helps the motion, negative resists it).
// Fixed-size: the plant copies it and evaluates it without allocating.
#include <array>
#include <cmath>
#include <cstddef>

namespace llrr::sim {

inline constexpr std::size_t kEffortMaxPoints = 32;

struct EffortCurve {
  std::size_t count = 0;  // 0: no curve
  std::array<double, kEffortMaxPoints> x{};  // time s (time curve) or phase in [0, 1)
  std::array<double, kEffortMaxPoints> torque_Nm{};
};

struct EffortScript {
  EffortCurve time;
  EffortCurve phase;
  double period_s = 1.0;  // of the phase curve
  double phase_start_s = 0.0;
  double assist_gain_Nm_s_rad = 0.0;
  double assist_torque_max_Nm = 5.0;

  bool scripted() const noexcept { return time.count > 0 || phase.count > 0; }
};

// The time- and phase-dependent part at time t (the plant samples it once per step).
double scripted_torque_Nm(const EffortScript& e, double t_s) noexcept;

inline double assist_torque_Nm(const EffortScript& e, double qd_rad_s) noexcept {
  const double tau = e.assist_gain_Nm_s_rad * qd_rad_s;
  const double m = e.assist_torque_max_Nm;
  return tau > m ? m : (tau < -m ? -m : tau);
}

}  // namespace llrr::sim
