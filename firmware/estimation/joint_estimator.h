#pragma once
// Drive feedback -> joint state: counts to model angles (gear ratio, zero offset, direction),
// a tracking-observer velocity, and the drive's torque at the joint Kg Km i.
#include <array>
#include <cstdint>

#include "firmware/control/control_types.h"
#include "firmware/estimation/encoder_unwrapper.h"
#include "firmware/estimation/estimator_config.h"
#include "firmware/estimation/tracking_observer.h"
#include "hal/types.h"

namespace llrr::firmware {

class JointEstimator {
 public:
  explicit JointEstimator(const EstimatorConfig& config = {}) noexcept;

  // Real-time. Takes the sample as the starting point (velocity 0) whether or not it is
  // flagged fresh: call it once the drives report, before the first update().
  void reset(const hal::Feedback& feedback) noexcept;

  // Real-time, no allocation, never blocks. dt_s is the control period (already clamped by the
  // caller to a sane range). Only fresh samples are used: a joint without one is predicted at
  // constant velocity, keeps its last current, and is flagged in JointState::predicted; the
  // supervisor decides when that becomes a staleness fault.
  JointState update(const hal::Feedback& feedback, double dt_s) noexcept;

  // Conversion helpers (real-time, exact up to one rounding of the product).
  double angle_rad(std::size_t joint, std::int64_t counts_from_zero) const noexcept {
    return rad_per_count_[joint] * static_cast<double>(counts_from_zero);
  }
  // Joint angle -> raw counts (nearest), for simulation backends and tests.
  std::int32_t counts_for_angle(std::size_t joint, double q_rad) const noexcept;

  // Cycles in a row without a fresh sample, per joint (saturates).
  std::uint32_t missed_samples(std::size_t joint) const noexcept { return missed_[joint]; }
  const EstimatorConfig& config() const noexcept { return config_; }
  double rad_per_count(std::size_t joint) const noexcept { return rad_per_count_[joint]; }

 private:
  EstimatorConfig config_;
  std::array<double, hal::kJointCount> rad_per_count_{};  // signed by direction
  std::array<double, hal::kJointCount> torque_per_amp_{};  // direction Kg Km
  std::array<EncoderUnwrapper, hal::kJointCount> unwrap_{};
  std::array<TrackingObserver, hal::kJointCount> observer_{};
  std::array<std::uint32_t, hal::kJointCount> missed_{};
  JointState last_{};
};

}  // namespace llrr::firmware
