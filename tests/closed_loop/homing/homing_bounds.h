#pragma once
// Independent bounds on end-stop homing in the world tests/closed_loop/homing/robot-alone.yaml
// (every stop 3000 N m/rad, 30 N m s/rad), from the robot description and the board's homing:
// section alone: how far off a homed zero can be, and how hard a joint can hit its stop. Shared
// by the in-process homing tests and the bench test that homes over CAN.
#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/config/board_config.h"
#include "hal/angle_counts.h"
#include "sim/params/robot_params.h"

namespace llrr::homing_test {

inline constexpr double kStopStiffness_Nm_rad = 3000.0;  // robot-alone.yaml, every stop
inline constexpr double kStopDamping_Nm_s_rad = 30.0;

struct JointBounds {
  double count_rad = 0.0;          // one motor count at the joint
  double static_push_Nm = 0.0;     // cap torque + full-lever gravity + breakaway friction
  double inertia_kg_m2 = 0.0;      // an upper bound over every pose
  double peak_torque_Nm = 0.0;     // energy bound of the contact
  double static_error_rad = 0.0;   // one count + static push / stiffness
};

// The board must have a homing: section.
inline std::array<JointBounds, 3> joint_bounds(const firmware::BoardConfig& b) {
  std::array<JointBounds, 3> out{};
  const auto& links = b.robot.links;
  for (std::size_t j = 0; j < 3; ++j) {
    JointBounds& jb = out[j];
    const auto& d = b.robot.drives[j];
    const firmware::HomingJointConfig& h = b.homing->joints[j];
    jb.count_rad = hal::encoder_rad_per_count(static_cast<double>(b.encoders.counts_per_motor_rev), d.gear_ratio);
    // Links j.. carried by the joint; distances along the straight chain bound every pose's.
    double lever_kg_m = 0.0, inertia = 0.0, along = 0.0;
    for (std::size_t i = j; i < 3; ++i) {
      const double r = along + links[i].com_m;
      lever_kg_m += links[i].mass_kg * r;
      inertia += sim::link_inertia_com_kg_m2(links[i]) + links[i].mass_kg * r * r;
      along += links[i].length_m;
    }
    jb.inertia_kg_m2 = inertia + d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
    const double gravity_Nm = 9.81 * lever_kg_m;
    jb.static_push_Nm = h.current_cap_A * d.torque_constant_Nm_A * d.gear_ratio + gravity_Nm + d.static_friction_Nm;
    const double v = h.velocity_max_rad_s;  // faster is a homing-overspeed fault
    const double F = jb.static_push_Nm;
    jb.peak_torque_Nm = F + std::sqrt(F * F + kStopStiffness_Nm_rad * jb.inertia_kg_m2 * v * v) + kStopDamping_Nm_s_rad * v;
    jb.static_error_rad = jb.count_rad + jb.static_push_Nm / kStopStiffness_Nm_rad;
  }
  return out;
}

}  // namespace llrr::homing_test
