#include "firmware/safety/frozen_encoder.h"

#include <cmath>

namespace llrr::firmware {

void FrozenEncoderDetector::restart(std::int32_t counts, double current_A) noexcept {
  have_counts_ = true;
  counts_ = counts;
  cycles_ = 0;
  integral_V_s_ = 0.0;
  i_start_A_ = current_A;
  i_prev_A_ = current_A;
}

void FrozenEncoderDetector::update(bool fresh, std::int32_t counts, double ref_speed_rad_s,
                                   double current_A, double applied_V, double dt_s) noexcept {
  const bool should_move = std::fabs(ref_speed_rad_s) > settings_.min_ref_speed_rad_s;
  const bool voltage_known = std::isfinite(applied_V) && std::isfinite(current_A) &&
                             std::isfinite(dt_s) && dt_s >= 0.0;
  if (!have_counts_) {
    if (fresh) restart(counts, current_A);
    return;
  }
  // A dead encoder need not stand on one count: a frozen disc at an edge, or a noisy line
  // receiver, toggles between two adjacent counts. So the window holds while the count stays
  // within one count of where it began; a joint that really moves leaves that band within a
  // few cycles (one count is 0.0046 deg: 1 ms at 5 deg/s), a standing one is told apart by
  // its back-EMF. The difference is taken on the int32 circle (the counter wraps).
  const std::int32_t step = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts) - static_cast<std::uint32_t>(counts_));
  const bool moved = fresh && (step > 1 || step < -1);
  if (!should_move || moved || (motor_.valid() && !voltage_known)) {
    if (fresh) {
      restart(counts, current_A);
    } else {
      restart(counts_, current_A);
    }
    return;
  }
  if (fresh) ++cycles_;
  if (motor_.valid()) {
    // Voltage is held over the period (zero-order hold); the current is averaged (trapezoid).
    integral_V_s_ += (applied_V - motor_.resistance_Ohm * 0.5 * (i_prev_A_ + current_A)) * dt_s;
  }
  i_prev_A_ = current_A;
}

double FrozenEncoderDetector::back_emf_motion_rad() const noexcept {
  if (!motor_.valid()) return 0.0;
  const double flux_V_s = integral_V_s_ - motor_.inductance_H * (i_prev_A_ - i_start_A_);
  return flux_V_s / (motor_.back_emf_V_s * motor_.gear_ratio);
}

bool FrozenEncoderDetector::frozen() const noexcept {
  if (cycles_ < settings_.cycles) return false;
  return !motor_.valid() || std::fabs(back_emf_motion_rad()) > settings_.min_motion_rad;
}

}  // namespace llrr::firmware
