#pragma once
// Mechanical end stops: a stiff spring-damper a few degrees beyond each hard limit, so a
// runaway ends somewhere physical. Allocation-free, noexcept (called in every RK4 stage).
#include "sim/params/robot_params.h"

namespace llrr::sim {

struct EndStopParams {
  bool present = true;
  double min_rad = 0.0;  // contact below this angle
  double max_rad = 0.0;  // contact above this angle
  double stiffness_Nm_rad = 3000.0;
  double damping_Nm_s_rad = 30.0;  // only while in contact, never pulls the joint in
};

// Torque the stops put on the joint (+ = +q direction). The spring acts on the penetration;
// the damper acts only while penetrating and is clipped so that the total never pulls the
// joint further into the stop (a stop can push, never hold on to a leaving joint).
inline double end_stop_torque_Nm(const EndStopParams& s, double q_rad, double qd_rad_s) noexcept {
  if (q_rad > s.max_rad) {
    const double f = -s.stiffness_Nm_rad * (q_rad - s.max_rad) - s.damping_Nm_s_rad * qd_rad_s;
    return f < 0.0 ? f : 0.0;
  }
  if (q_rad < s.min_rad) {
    const double f = s.stiffness_Nm_rad * (s.min_rad - q_rad) - s.damping_Nm_s_rad * qd_rad_s;
    return f > 0.0 ? f : 0.0;
  }
  return 0.0;
}

// Elastic energy stored in the stop's spring, J.
inline double end_stop_energy_J(const EndStopParams& s, double q_rad) noexcept {
  double p = 0.0;
  if (q_rad > s.max_rad) p = q_rad - s.max_rad;
  if (q_rad < s.min_rad) p = s.min_rad - q_rad;
  return 0.5 * s.stiffness_Nm_rad * p * p;
}

}  // namespace llrr::sim
