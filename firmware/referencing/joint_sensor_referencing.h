#pragma once
// Referencing the incremental motor encoders to the joint-side absolute sensors: the drive's
// counter starts wherever the joint is at power-up, so the firmware does not know the angle
// until every joint has reported a fresh, ok joint-sensor sample. From each joint's first such
// sample it sets the motor encoder's zero offset so that the motor-derived angle equals the
// joint sensor's at that instant:
//   zero = counts - round(q_joint / rad_per_count)      (int32 circle, as the drive counts)
// Nothing is enabled before (the session polls this before it plans the exercise).
// Real-time safe: fixed-size state, no allocation, noexcept.
#include <array>
#include <cstdint>

#include "firmware/estimation/estimator_config.h"
#include "firmware/referencing/joint_sensor_geometry.h"
#include "hal/types.h"

namespace llrr::firmware {

class JointSensorReferencer {
 public:
  void configure(const JointSensorGeometry& geometry, const EstimatorConfig& estimator) noexcept;

  // Takes this read's joint-sensor samples; returns done().
  bool update(const hal::Feedback& feedback) noexcept;
  bool done() const noexcept { return referenced_[0] && referenced_[1] && referenced_[2]; }
  bool referenced(std::size_t joint) const noexcept { return referenced_[joint]; }
  // A fresh sample flagged not-ok was seen on the joint (and no ok one yet).
  bool reported_not_ok(std::size_t joint) const noexcept { return not_ok_[joint]; }
  // The motor encoder zero offsets to put in EstimatorConfig (the board's, for joints not
  // referenced yet).
  const std::array<std::int32_t, hal::kJointCount>& zero_offset_counts() const noexcept { return zero_; }
  // The joint-sensor angle each joint was referenced at, rad.
  const std::array<double, hal::kJointCount>& angle_rad() const noexcept { return angle_rad_; }
  hal::TimeNs time_ns() const noexcept { return time_ns_; }  // of the last joint's sample

 private:
  JointSensorGeometry geometry_{};
  std::array<double, hal::kJointCount> rad_per_count_{};  // signed by direction, as the estimator's
  std::array<std::int32_t, hal::kJointCount> zero_{};
  std::array<double, hal::kJointCount> angle_rad_{};
  std::array<bool, hal::kJointCount> referenced_{};
  std::array<bool, hal::kJointCount> not_ok_{};
  hal::TimeNs time_ns_ = 0;
};

}  // namespace llrr::firmware
