#pragma once
// Impedance / assist-as-needed: what the patient feels around the reference at 100 %
// guidance, and how much of the robot's own weight and friction is compensated.
#include <array>

namespace llrr::firmware {

struct ImpedanceConfig {
  // Full-guidance impedance. 100 N m/rad at the knee: 10 degrees of lag take 17 N m, about
  // twice the shank-and-foot weight torque, so a passive leg is carried along.
  std::array<double, 3> stiffness_Nm_rad{150.0, 100.0, 30.0};
  std::array<double, 3> damping_Nm_s_rad{6.0, 4.0, 1.0};
  double guidance_percent = 100.0;         // level at start (and after reset)
  double guidance_rate_percent_s = 50.0;   // 0 -> 100 % takes 2 s
  // Scaled by guidance too, so 0 % stays transparent: Mbar(q) qdd_ref.
  bool inertia_feedforward = true;
  bool rotor_inertia = true;
  // Compensations (always on, independent of guidance): G(q) and, as fractions of the
  // robot's Fc and b, Fc tanh(qd / eps) + b qd on the measured velocity. Back-EMF is
  // compensated by this fraction of Ke Kg qd: the electrical damping Kg^2 Km Ke / R
  // (6.9 N m s/rad at the joint) would otherwise dominate what the patient feels.
  bool gravity_compensation = true;
  double coulomb_compensation = 0.8;
  double viscous_compensation = 0.5;
  double back_emf_compensation = 0.8;
  double coulomb_smoothing_rad_s = 0.05;
};

}  // namespace llrr::firmware
