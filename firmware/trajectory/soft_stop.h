#pragma once
// Soft stop: from any reference state (pos, vel, acc) to rest, continuous in position,
// velocity and acceleration. With the end position left free, the minimum-jerk solution is a
// quartic (fifth-derivative zero at the end) that travels vel T / 2 + acc T^2 / 12.
//
// Limit-aware (SoftStopLimits::active): the stop never plans a joint past its bound (the hard
// limit minus a margin), nor so that its linear coast envelope, q + qd brake_time (room for a
// joint cut on the way by another fault; JointSafetyLimits::brake_time_s), passes it on the way. When the nominal stop would, every joint stops sooner (harder), as far
// as the torque each actuator can spare lets it; a joint that still cannot stop in time ends
// AT its bound in the time that takes and holds there while the others finish.
// firmware/safety/README.md, "Controlled stop near a limit".
#include <array>
#include <limits>

#include "firmware/trajectory/quintic.h"

namespace llrr::firmware {

// What one joint's stop must respect, and what its actuator can give it (derived from the
// robot description and the board's limits by controlled_stop_limits(),
// firmware/config/stop_bounds.h). The defaults bound nothing.
struct SoftStopJointBound {
  double min_rad = -std::numeric_limits<double>::infinity();  // never planned below ...
  double max_rad = std::numeric_limits<double>::infinity();   // ... nor above
  // The linear coast envelope (JointSafetyLimits::brake_time_s): q + qd * brake_time_s is kept
  // inside [predict_min_rad, predict_max_rad] (the hard limits, less a slack for the tracking
  // error) along the stop, when it is there at the stop's start. Not the supervisor's fault-14
  // prediction (coast_prediction.h), which is not asked during a stop.
  double brake_time_s = 0.0;
  double predict_min_rad = -std::numeric_limits<double>::infinity();
  double predict_max_rad = std::numeric_limits<double>::infinity();
  // Joint torque left for braking while moving towards max / min: the actuator's torque minus
  // the worst-case gravity pushing that way (<= 0: no deceleration can be promised).
  double budget_up_Nm = std::numeric_limits<double>::infinity();
  double budget_down_Nm = std::numeric_limits<double>::infinity();
  // Bounds over the joint range: |M_jk| (kg m^2, the rotor's reflected inertia on the
  // diagonal) and |h_jkl| of the Coriolis/centrifugal torque (C qd)_j = sum_kl h_jkl qd_k qd_l.
  std::array<double, 3> inertia_kg_m2{};
  std::array<double, 9> coriolis_kg_m2{};
};

struct SoftStopLimits {
  bool active = false;  // false: the nominal stop, whatever the limits
  std::array<SoftStopJointBound, 3> joint{};
};

struct SoftStopSettings {
  // Peak deceleration aimed for, from the velocity at the stop (the quartic peaks at 1.5 v / T).
  double deceleration_rad_s2 = 20.0;
  double min_duration_s = 0.25;
  SoftStopLimits limits{};
};

class SoftStop {
 public:
  SoftStop() = default;
  // Real-time (no allocation, bounded work): all joints stop together, in the time the fastest
  // one needs, shortened where a bound requires it (see the file comment).
  static SoftStop from_state(const Sample3& at, const SoftStopSettings& settings) noexcept;
  // The longest stop these settings produce from speeds up to max_speed_rad_s (a bound: a
  // limit-aware stop is never longer than the nominal one).
  static double max_duration_s(double max_speed_rad_s, const SoftStopSettings& settings) noexcept;
  // The deceleration joint j's actuator can promise while moving in direction sign(vel_j) at
  // the velocities vel (rad/s^2; the other joints at rest): (budget - Coriolis) / |M_jj|.
  static double deceleration_bound_rad_s2(const SoftStopLimits& limits, std::size_t j, const Vec3& vel) noexcept;

  // Real-time. tau since the stop began, clamped to [0, duration]; afterwards a hold at rest.
  Sample3 eval(double tau_s) const noexcept;
  double duration_s() const noexcept { return duration_s_; }
  // Joint j's own duration: duration_s(), or less for a joint that ends at its bound first.
  double joint_duration_s(std::size_t j) const noexcept { return joint_[j].duration_s(); }
  Vec3 end_pos() const noexcept { return eval(duration_s_).pos; }

 private:
  std::array<Quintic, 3> joint_{};
  double duration_s_ = 0.0;
};

}  // namespace llrr::firmware
