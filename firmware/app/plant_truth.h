#pragma once
// What really happened to the simulated limb in a session on the plant backend, read from
// the backend's truth accessors once the loop has ended, for summary.json's `truth` (the
// controller, estimator and supervisor never see it). Model angles in degrees, joint order
// hip, knee, ankle. Not real-time.
#include <array>
#include <optional>

namespace llrr::hal {
class PlantHardware;
}  // namespace llrr::hal

namespace llrr::firmware {

struct PlantTruth {
  std::array<double, 3> min_q_deg{};    // true angles since the backend's start()
  std::array<double, 3> max_q_deg{};
  std::array<double, 3> final_q_deg{};  // at the end of the session
  std::array<double, 3> end_stop_peak_torque_Nm{};  // 0 = never touched (or no end stops)
  // Peak winding temperature per motor; none when the plant has no thermal model (no world).
  std::optional<std::array<double, 3>> peak_winding_temp_C;
};

PlantTruth plant_truth(const hal::PlantHardware& plant);

}  // namespace llrr::firmware
