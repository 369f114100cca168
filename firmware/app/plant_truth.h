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

struct SafetyLimits;

struct PlantTruth {
  std::array<double, 3> min_q_deg{};    // true angles since the backend's start()
  std::array<double, 3> max_q_deg{};
  std::array<double, 3> final_q_deg{};  // at the end of the session
  std::array<double, 3> end_stop_peak_torque_Nm{};  // 0 = never touched (or no end stops)
  // Peak winding temperature per motor; none when the plant has no thermal model (no world).
  std::optional<std::array<double, 3>> peak_winding_temp_C;
  // Every joint below PlantHardware::kStandstillSpeed_rad_s for kStandstillHold_s at the end,
  // and since when (plant time, s since the backend's start; 0 = never moved).
  bool standstill_reached = false;
  double standstill_at_s = 0.0;
  // Largest true movement of each joint after its bridge last went off; none for a joint
  // whose bridge was never on.
  std::array<std::optional<double>, 3> moved_after_power_off_deg{};
  // Distance from the true angle's extremes to the board's hard limits, min over both ends;
  // negative = the joint went past a hard limit. Filled when the limits are given.
  std::optional<std::array<double, 3>> min_margin_to_hard_limit_deg;
};

// `limits` (the board's, model angles) fills min_margin_to_hard_limit_deg.
PlantTruth plant_truth(const hal::PlantHardware& plant, const SafetyLimits* limits = nullptr);

}  // namespace llrr::firmware
