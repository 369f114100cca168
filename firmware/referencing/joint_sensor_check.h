#pragma once
// The cross-check of each joint's two position measurements once referenced: the motor
// encoder through the gearbox (what the controller uses) and the joint-side sensor on the
// gearbox output. Every fresh joint-sensor sample is compared with the motor-derived angle at
// the same instant; a difference beyond the board's tolerance is a mismatch (gear slip, a
// frozen or miscounting motor encoder, a stuck or jumped joint sensor), a sample flagged
// not-ok or no fresh ok sample for lost_timeout_ns is a lost sensor. The verdict of the
// last sample holds until the next one, so a condition stays present between samples.
// Nothing here looks at the reference: a hold or a slow CPM is checked as well as a sweep.
// Real-time: fixed-size state, no allocation, noexcept.
#include <cstdint>

#include "firmware/referencing/joint_sensor_geometry.h"
#include "hal/types.h"

namespace llrr::firmware {

class JointSensorCheck {
 public:
  struct Verdict {
    bool mismatch = false;
    double mismatch_rad = 0.0;  // joint sensor - motor-derived, at the last sample
    bool lost = false;
    // Why lost: the sensor's not-ok flag (age 0), or the age of the last ok sample, s.
    double lost_age_s = 0.0;
  };

  void configure(const JointSensorJoint& joint, hal::TimeNs lost_timeout_ns) noexcept {
    joint_ = joint;
    lost_timeout_ns_ = lost_timeout_ns;
    reset();
  }
  void reset() noexcept {
    started_ = false;
    verdict_ = Verdict{};
  }

  // One cycle. q_motor_rad / qd_rad_s: the motor-derived angle and velocity at the motor
  // sample time motor_time_ns (the estimator's, zero offset from referencing).
  const Verdict& update(hal::TimeNs now_ns, const hal::JointFeedback& f, double q_motor_rad, double qd_rad_s,
                        hal::TimeNs motor_time_ns) noexcept {
    if (!started_) {
      started_ = true;
      last_ok_ns_ = now_ns;  // the sensor was read when the joint was referenced, just before
      prev_now_ns_ = now_ns;
    }
    // A drive that does not answer sends no sensor frames either: that silence is the drive's
    // (the stale-feedback check's, or the start's "no feedback"), not a lost sensor, so the
    // sensor's clock pauses while the drive's feedback is missing.
    const hal::TimeNs elapsed = now_ns - prev_now_ns_;
    prev_now_ns_ = now_ns;
    if (!f.fresh) {
      last_ok_ns_ += elapsed;
      return verdict_;
    }
    if (f.joint_sensor_fresh) {
      if (!f.joint_sensor_ok) {
        verdict_.mismatch = false;
        not_ok_ = true;
      } else {
        not_ok_ = false;
        last_ok_ns_ = f.joint_sensor_time_ns;
        // The motor angle carried to the joint sensor's sample instant (the same instant on
        // the bus and in the plant; a drive that samples them apart is corrected here).
        const double skew_s = 1e-9 * static_cast<double>(f.joint_sensor_time_ns - motor_time_ns);
        const double q_motor_at_sample = q_motor_rad + qd_rad_s * skew_s;
        const double d = joint_sensor_angle_rad(joint_, f.joint_sensor_raw) - q_motor_at_sample;
        verdict_.mismatch_rad = d;
        verdict_.mismatch = !(d <= joint_.tolerance_rad && d >= -joint_.tolerance_rad);
      }
    }
    const hal::TimeNs age = now_ns - last_ok_ns_;
    verdict_.lost = not_ok_ || age > lost_timeout_ns_;
    verdict_.lost_age_s = not_ok_ ? 0.0 : 1e-9 * static_cast<double>(age);
    return verdict_;
  }

  const Verdict& verdict() const noexcept { return verdict_; }

 private:
  JointSensorJoint joint_{};
  hal::TimeNs lost_timeout_ns_ = 20'000'000;
  bool started_ = false;
  bool not_ok_ = false;
  hal::TimeNs last_ok_ns_ = 0;
  hal::TimeNs prev_now_ns_ = 0;
  Verdict verdict_{};
};

}  // namespace llrr::firmware
