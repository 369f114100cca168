#include "firmware/referencing/joint_sensor_referencing.h"

#include <cmath>
#include <numbers>

#include "hal/angle_counts.h"

namespace llrr::firmware {

void JointSensorReferencer::configure(const JointSensorGeometry& geometry, const EstimatorConfig& estimator) noexcept {
  geometry_ = geometry;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const double dir = estimator.direction[j] < 0 ? -1.0 : 1.0;
    rad_per_count_[j] = dir * hal::encoder_rad_per_count(estimator.counts_per_motor_rev, estimator.gear_ratio[j]);
    zero_[j] = estimator.zero_offset_counts[j];
  }
  referenced_ = {};
  not_ok_ = {};
  angle_rad_ = {};
  time_ns_ = 0;
}

bool JointSensorReferencer::update(const hal::Feedback& feedback) noexcept {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const hal::JointFeedback& f = feedback.joints[j];
    // Motor counts and joint sensor of the same read: the drive samples both together.
    if (referenced_[j] || !f.joint_sensor_fresh || !f.fresh) continue;
    if (!f.joint_sensor_ok) {
      not_ok_[j] = true;
      continue;
    }
    const double q = joint_sensor_angle_rad(geometry_.joints[j], f.joint_sensor_raw);
    const auto from_zero = static_cast<std::int64_t>(std::llround(q / rad_per_count_[j]));
    zero_[j] = static_cast<std::int32_t>(static_cast<std::uint32_t>(f.encoder_counts) -
                                         static_cast<std::uint32_t>(static_cast<std::uint64_t>(from_zero)));
    angle_rad_[j] = q;
    referenced_[j] = true;
    not_ok_[j] = false;
    time_ns_ = f.joint_sensor_time_ns;
  }
  return done();
}

}  // namespace llrr::firmware
