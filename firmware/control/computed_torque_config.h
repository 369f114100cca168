#pragma once
// Gains and options of the computed-torque controller (README.md: equations and tuning).
#include <array>

namespace llrr::firmware {

struct ComputedTorqueConfig {
  // Outer PD(+I) in acceleration units: qdd_cmd = qdd_ref + kp e + kd e' + ki int(e).
  // kp = wn^2, kd = 2 zeta wn with wn = 40 rad/s (6.4 Hz), zeta = 1: fast against the
  // 0.5 Hz exercises, slow against the 1 kHz loop and the 50 Hz velocity observer.
  std::array<double, 3> kp_1_s2{1600.0, 1600.0, 1600.0};
  std::array<double, 3> kd_1_s{80.0, 80.0, 80.0};
  // ki = 16000 1/s^3: s^3 + kd s^2 + kp s + ki has its slow pole near 13 rad/s (2 Hz), well
  // inside the Routh bound kd kp = 128000. It removes what the model gets wrong at rest and in
  // slow motion (a heavier leg, the patient's passive torques, friction): in the heavy-leg
  // world the ankle's cpm-knee error drops from 0.56 to 0.06 deg rms (README.md, "In the
  // worlds"). The clamp bounds what it can add, 50 rad/s^2 through M.
  std::array<double, 3> ki_1_s3{16000.0, 16000.0, 16000.0};
  std::array<double, 3> integrator_limit_rad_s2{50.0, 50.0, 50.0};
  // Model options: reflected rotor inertia Kg^2 Im on M's diagonal; friction feedforward as
  // this fraction of the robot's Fc and b (Coulomb on tanh(qd_ref / eps), viscous on qd).
  bool rotor_inertia = true;
  double friction_compensation = 1.0;
  double coulomb_smoothing_rad_s = 0.01;
  // L di_des/dt term of the motor model (from the change of i_des over one period).
  bool inductance_feedforward = false;
  // Inner PI current loop (current_loop.h). On by default: on the full plant it tracks the
  // seated gait 5x better at the ankle, whose tiny inertia exposes the L/R = 2.2 ms current
  // lag (README.md, "Current loop: on or off").
  bool current_loop = true;
  std::array<double, 3> current_kp_V_A{1.0, 1.0, 1.0};
  std::array<double, 3> current_ki_V_A_s{460.0, 460.0, 460.0};  // kp R / L: cancels the electrical pole
  std::array<double, 3> current_integrator_limit_V{4.0, 4.0, 4.0};
};

}  // namespace llrr::firmware
