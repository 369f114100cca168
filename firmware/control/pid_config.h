#pragma once
// Gains of the joint PID, per joint (hip, knee, ankle), tuned on the full plant (gravity,
// friction, motor circuits) at 1 kHz on a 24 V supply; see README.md for the figures.
#include <array>
#include <cstdint>

namespace llrr::firmware {

struct PidConfig {
  enum class Derivative : std::uint8_t {
    kOnError = 0,        // kd (qd_ref - qd): damps the tracking error, follows moving references
    kOnMeasurement = 1,  // -kd qd: no kick on reference steps, brakes moving references
  };
  std::array<double, 3> kp_V_rad{400.0, 300.0, 100.0};
  std::array<double, 3> ki_V_rad_s{4000.0, 3000.0, 1000.0};  // V per (rad s)
  std::array<double, 3> kd_V_s_rad{8.0, 4.0, 1.0};
  Derivative derivative = Derivative::kOnError;
  // First-order low-pass on the D term; 0 disables it (the estimator's velocity is already
  // filtered by its observer).
  double derivative_filter_Hz = 0.0;
  // Integrator clamp, V: a hard bound on what the integral can ever contribute.
  std::array<double, 3> integrator_limit_V{24.0, 24.0, 12.0};  // supine, the hip weight alone needs 22 V
  // Back-calculation gain, 1/s: while saturated the integral is pulled back by
  // kt (u_sat - u_unsat) so it stops winding up; ~1/Ti is the usual choice.
  double anti_windup_gain_1_s = 20.0;
  // Reference feedforward: kv qd_ref + ka qdd_ref. The default kv cancels back-EMF and
  // viscous friction at the reference speed (Ke Kg + R b / (Kg Km) = 6.4 V s/rad); ka is
  // R J / (Kg Km) for a typical inertia of each joint.
  std::array<double, 3> kv_V_s_rad{6.4, 6.4, 6.4};
  std::array<double, 3> ka_V_s2_rad{0.8, 0.25, 0.02};
};

}  // namespace llrr::firmware
