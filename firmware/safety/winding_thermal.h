#pragma once
// The motor winding's temperature estimated from the measured current alone (the firmware has
// no winding sensor and never sees the world's temperature): a first-order thermal model,
//   C dT/dt = i^2 R(T) - (T - T_ambient) / R_th,   R(T) = R_ref (1 + alpha (T - T_ref)),
//   C = time_constant / R_th,
// integrated once per cycle from ambient_C at the session's start. An I^2 t check with the
// copper's resistance rise: at constant current it trips no later than the winding would
// reach the trip temperature (the model is the winding's own, with a worst-case ambient).
// Real-time: a few flops per cycle, noexcept.
#include <cmath>

namespace llrr::firmware {

struct WindingThermalSettings {
  double thermal_resistance_K_W = 4.0;  // winding to ambient
  double time_constant_s = 600.0;       // winding to ambient
  double ambient_C = 40.0;              // assumed at the start and around the motor: the worst case
  double winding_limit_C = 155.0;       // insulation class F (IEC 60034-1 classes)
  double margin_K = 10.0;               // trip this far below the limit
  double resistance_ref_C = 25.0;       // temperature at which the drive's resistance_Ohm holds
  double copper_alpha_per_K = 0.0039;   // copper: R rises 0.39 % per kelvin
  double trip_C() const noexcept { return winding_limit_C - margin_K; }
};

class WindingThermalEstimator {
 public:
  void configure(const WindingThermalSettings& s, double resistance_Ohm) noexcept {
    s_ = s;
    r_ref_Ohm_ = resistance_Ohm;
    capacity_J_K_ = s.time_constant_s / s.thermal_resistance_K_W;
    reset();
  }
  void reset() noexcept {
    temperature_C_ = s_.ambient_C;
    peak_C_ = s_.ambient_C;
  }
  // One step of dt_s with the measured current (a NaN reading counts as no heating; the
  // over-current check trips on it).
  void update(double current_A, double dt_s) noexcept {
    if (!(dt_s > 0.0) || !std::isfinite(current_A)) return;
    const double r = r_ref_Ohm_ * (1.0 + s_.copper_alpha_per_K * (temperature_C_ - s_.resistance_ref_C));
    const double heat_W = current_A * current_A * r;
    const double loss_W = (temperature_C_ - s_.ambient_C) / s_.thermal_resistance_K_W;
    temperature_C_ += dt_s * (heat_W - loss_W) / capacity_J_K_;
    peak_C_ = std::fmax(peak_C_, temperature_C_);
  }
  double temperature_C() const noexcept { return temperature_C_; }
  double peak_C() const noexcept { return peak_C_; }
  bool over() const noexcept { return temperature_C_ >= s_.trip_C(); }
  const WindingThermalSettings& settings() const noexcept { return s_; }

 private:
  WindingThermalSettings s_{};
  double r_ref_Ohm_ = 0.0;
  double capacity_J_K_ = 150.0;
  double temperature_C_ = 40.0;
  double peak_C_ = 40.0;
};

}  // namespace llrr::firmware
