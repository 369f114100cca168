#include "firmware/app/plant_truth.h"

#include <numbers>

#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {

PlantTruth plant_truth(const hal::PlantHardware& plant) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  PlantTruth t;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    t.min_q_deg[j] = plant.min_q_rad()[e] * kDeg;
    t.max_q_deg[j] = plant.max_q_rad()[e] * kDeg;
    t.final_q_deg[j] = plant.plant().state().q_rad[e] * kDeg;
    t.end_stop_peak_torque_Nm[j] = plant.end_stop_peak_torque_Nm()[e];
  }
  if (plant.has_thermal_model()) {
    const sim::Vec3& T = plant.peak_winding_temperature_C();
    t.peak_winding_temp_C = std::array<double, 3>{T[0], T[1], T[2]};
  }
  return t;
}

}  // namespace llrr::firmware
