#include "firmware/app/plant_truth.h"

#include <algorithm>
#include <numbers>

#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {

PlantTruth plant_truth(const hal::PlantHardware& plant, const SafetyLimits* limits) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  PlantTruth t;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    t.min_q_deg[j] = plant.min_q_rad()[e] * kDeg;
    t.max_q_deg[j] = plant.max_q_rad()[e] * kDeg;
    t.final_q_deg[j] = plant.plant().state().q_rad[e] * kDeg;
    t.end_stop_peak_torque_Nm[j] = plant.end_stop_peak_torque_Nm()[e];
    if (plant.bridge_ever_on(j)) t.moved_after_power_off_deg[j] = plant.moved_since_bridge_off_rad()[e] * kDeg;
  }
  t.standstill_at_s = plant.last_motion_s();
  t.standstill_reached = plant.time_s() - plant.last_motion_s() >= hal::PlantHardware::kStandstillHold_s;
  if (limits != nullptr) {
    std::array<double, 3> m{};
    for (std::size_t j = 0; j < 3; ++j) {
      const JointSafetyLimits& l = limits->joints[j];
      m[j] = std::min(t.min_q_deg[j] - l.hard_min_rad * kDeg, l.hard_max_rad * kDeg - t.max_q_deg[j]);
    }
    t.min_margin_to_hard_limit_deg = m;
  }
  if (plant.has_thermal_model()) {
    const sim::Vec3& T = plant.peak_winding_temperature_C();
    t.peak_winding_temp_C = std::array<double, 3>{T[0], T[1], T[2]};
  }
  return t;
}

}  // namespace llrr::firmware
