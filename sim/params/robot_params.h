#pragma once
// Physical description of the robot: links, drives, gravity. Plain data with the
// paper's Table 2 values as defaults (Gam et al., "Mathematical modeling and simulation
// of a 3 DOFs lower limb rehabilitation robot"). Joint order: hip, knee, ankle.
#include <array>
#include <cstddef>

namespace llrr::sim {

inline constexpr std::size_t kJointCount = 3;

// A link: COM at com_m from its proximal joint, on the line to the distal joint. Its
// inertia about the COM (normal to the plane) is inertia_com_kg_m2, or, when that is
// negative (the default), a slender rod's m l^2 / 12.
struct LinkParams {
  double mass_kg = 0.0;
  double length_m = 0.0;
  double com_m = 0.0;  // a_i, 0 <= a_i <= l_i
  double inertia_com_kg_m2 = -1.0;
};

// The inertia about the COM that the dynamics use (see LinkParams).
inline double link_inertia_com_kg_m2(const LinkParams& link) noexcept {
  return link.inertia_com_kg_m2 >= 0.0 ? link.inertia_com_kg_m2
                                       : link.mass_kg * link.length_m * link.length_m / 12.0;
}

// One drive: brushed DC motor + gearbox + joint-side friction.
struct DriveParams {
  double static_friction_Nm = 0.9;      // Fs, breakaway torque at the joint
  double coulomb_friction_Nm = 0.8;     // Fc
  double viscous_friction_Nm_s = 1.2;   // b, N m per rad/s at the joint
  double torque_constant_Nm_A = 0.08;   // Km (motor side)
  double back_emf_V_s = 0.287;          // Ke, V per rad/s of the rotor (see README: Ke != Km)
  double inductance_H = 0.0026;         // L
  double resistance_Ohm = 1.2;          // R
  double rotor_inertia_kg_m2 = 0.000025;  // Im (motor side)
  double gear_ratio = 19.0;             // Kg, omega_motor = Kg * qd
};

struct RobotParams {
  std::array<LinkParams, kJointCount> links{{
      {3.2, 0.40, 0.200},   // thigh
      {3.1, 0.48, 0.240},   // shank
      {0.25, 0.33, 0.165},  // foot
  }};
  std::array<DriveParams, kJointCount> drives{};
  // Gravity in the base frame (x horizontal, y up): default 9.81 m/s^2 along -y.
  std::array<double, 2> gravity_m_s2{0.0, -9.81};
  // Half-width of the velocity band in which a joint may stick (Karnopp). See
  // sim/drive/friction.h and sim/README.md for why 0.01 rad/s.
  double stiction_velocity_band_rad_s = 1e-2;
};

}  // namespace llrr::sim
