#pragma once
// One joint drive: brushed DC motor, gearbox, joint-side friction. The motor equations in
// joint coordinates (omega_motor = Kg qd):
//   L di/dt = U - R i - Ke Kg qd          (U = 0: shorted terminals, back-EMF braking)
//   tau_motor = Kg Km i                    (at the joint)
//   J_rotor  = Kg^2 Im                     (reflected to the joint)
// Ke (V s/rad) and Km (N m/A) are kept as the paper gives them (0.287 vs 0.08); see
// sim/README.md for what Ke != Km means for the energy balance.
#include "sim/params/robot_params.h"

namespace llrr::sim {

// Products of the drive parameters that the per-step path uses.
struct DriveConstants {
  double torque_Nm_A = 0.0;    // Kg Km
  double emf_V_s = 0.0;        // Ke Kg, volts per rad/s of the joint
  double resistance_Ohm = 0.0;
  double inv_inductance_1_H = 0.0;
  double rotor_kg_m2 = 0.0;    // Kg^2 Im
};

inline DriveConstants make_drive_constants(const DriveParams& d) noexcept {
  DriveConstants c;
  c.torque_Nm_A = d.gear_ratio * d.torque_constant_Nm_A;
  c.emf_V_s = d.back_emf_V_s * d.gear_ratio;
  c.resistance_Ohm = d.resistance_Ohm;
  c.inv_inductance_1_H = 1.0 / d.inductance_H;
  c.rotor_kg_m2 = d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
  return c;
}

inline double current_rate_A_s(const DriveConstants& c, double u_V, double i_A, double qd_rad_s) noexcept {
  return (u_V - c.resistance_Ohm * i_A - c.emf_V_s * qd_rad_s) * c.inv_inductance_1_H;
}

// Analytic steady joint speed of a bare drive (no links) at constant U, for U large enough to
// overcome Coulomb friction: Kg Km (U - Ke Kg qd)/R = Fc + b qd.
inline double bare_drive_steady_speed_rad_s(const DriveParams& d, double u_V) noexcept {
  const double kt = d.gear_ratio * d.torque_constant_Nm_A;
  return (kt * u_V / d.resistance_Ohm - d.coulomb_friction_Nm) /
         (d.viscous_friction_Nm_s + kt * d.back_emf_V_s * d.gear_ratio / d.resistance_Ohm);
}

}  // namespace llrr::sim
