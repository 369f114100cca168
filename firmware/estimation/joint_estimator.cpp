#include "firmware/estimation/joint_estimator.h"

#include <cmath>
#include <limits>

#include "hal/angle_counts.h"

namespace llrr::firmware {

JointEstimator::JointEstimator(const EstimatorConfig& config) noexcept : config_(config) {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const double dir = config_.direction[j] < 0 ? -1.0 : 1.0;
    rad_per_count_[j] = dir * hal::encoder_rad_per_count(config_.counts_per_motor_rev, config_.gear_ratio[j]);
    torque_per_amp_[j] = dir * config_.gear_ratio[j] * config_.torque_constant_Nm_A[j];
    observer_[j].configure(config_.velocity_bandwidth_Hz, config_.velocity_damping);
  }
}

void JointEstimator::reset(const hal::Feedback& feedback) noexcept {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const hal::JointFeedback& f = feedback.joints[j];
    unwrap_[j].reset(f.encoder_counts, config_.zero_offset_counts[j]);
    const double q = angle_rad(j, unwrap_[j].counts());
    observer_[j].reset(q, 0.0);
    missed_[j] = 0;
    last_.q_rad[j] = q;
    last_.qd_rad_s[j] = 0.0;
    // Current and torque in the joint's sign convention (direction applied).
    const double dir = config_.direction[j] < 0 ? -1.0 : 1.0;
    last_.current_A[j] = dir * static_cast<double>(f.current_A);
    last_.torque_Nm[j] = torque_per_amp_[j] * static_cast<double>(f.current_A);
    last_.predicted[j] = false;
  }
}

JointState JointEstimator::update(const hal::Feedback& feedback, double dt_s) noexcept {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const hal::JointFeedback& f = feedback.joints[j];
    if (f.fresh) {
      const double q = angle_rad(j, unwrap_[j].update(f.encoder_counts));
      observer_[j].update(q, dt_s);
      missed_[j] = 0;
      // The measured angle, not the observer's: it is exact to one count and has no lag.
      last_.q_rad[j] = q;
      const double dir = config_.direction[j] < 0 ? -1.0 : 1.0;
      last_.current_A[j] = dir * static_cast<double>(f.current_A);
      last_.torque_Nm[j] = torque_per_amp_[j] * static_cast<double>(f.current_A);
      last_.predicted[j] = false;
    } else {
      observer_[j].predict(dt_s);
      if (missed_[j] < std::numeric_limits<std::uint32_t>::max()) ++missed_[j];
      last_.q_rad[j] = observer_[j].q_rad();
      last_.predicted[j] = true;
    }
    last_.qd_rad_s[j] = observer_[j].qd_rad_s();
  }
  return last_;
}

std::int32_t JointEstimator::counts_for_angle(std::size_t joint, double q_rad) const noexcept {
  const double c = std::nearbyint(q_rad / rad_per_count_[joint]);
  const auto rel = static_cast<std::int64_t>(c);
  // Back onto the int32 circle the drive counts on.
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(rel)) +
                                   static_cast<std::uint32_t>(config_.zero_offset_counts[joint]));
}

}  // namespace llrr::firmware
