#pragma once
// First-order winding temperature of one motor (one thermal node, winding to ambient):
//   C dT/dt = i^2 R(T) - (T - T_amb) / R_th,   C = tau / R_th,
//   R(T) = R_ref (1 + alpha (T - T_ref))        (copper: alpha = 0.0039 /K)
// The plant integrates it once per step (sim/README.md, "Winding temperature").
namespace llrr::sim {

struct ThermalParams {
  double ambient_C = 25.0;
  double initial_C = 25.0;
  double thermal_resistance_K_W = 3.0;  // winding to ambient
  double time_constant_s = 60.0;        // winding to ambient
  double resistance_ref_C = 25.0;       // temperature at which the drive's resistance_Ohm holds
  double copper_alpha_per_K = 0.0039;   // copper: R rises 0.39 % per kelvin
};

inline double winding_resistance_Ohm(const ThermalParams& p, double resistance_ref_Ohm, double T_C) noexcept {
  return resistance_ref_Ohm * (1.0 + p.copper_alpha_per_K * (T_C - p.resistance_ref_C));
}

// dT/dt for a heat input `power_W` (i^2 R(T), computed by the caller) at temperature T.
inline double winding_temperature_rate_K_s(const ThermalParams& p, double power_W, double T_C) noexcept {
  return (power_W * p.thermal_resistance_K_W - (T_C - p.ambient_C)) / p.time_constant_s;
}

}  // namespace llrr::sim
