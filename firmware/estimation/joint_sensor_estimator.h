#pragma once
// The joint state from the joint-side sensors alone: the position and velocity a joint runs
// on once its motor encoder has failed (firmware/safety/README.md, "Holding on the healthy
// channel"). It runs from the session's start on every board with joint sensors, so it has
// converged long before it is needed.
//
// The sensor samples slower than the loop (every 5 ms per joint on the sim board, the plant
// backend and the bus alike) and is quantised to 2 pi / 2^bits (0.022 deg at 14 bits): a
// finite difference of two samples ripples by a count per period (0.077 rad/s). So the same
// type-2 tracking observer as the motor's (tracking_observer.h) is corrected at each fresh ok
// sample, with the sample interval as its step, and predicted at constant velocity in the
// cycles between: the angle it reports is the extrapolation to now (no sample-and-hold lag of
// up to one sample period), the velocity is the observer's. At a 5 ms sample interval the
// correction gains kp Ts = 2 zeta wn Ts and ki Ts^2 must keep the sampled loop's poles, the
// roots of z^2 - (2 - kp Ts - ki Ts^2) z + (1 - kp Ts), inside the unit circle: at the default
// 16 Hz, zeta = 1, kp Ts = 1.01, ki Ts^2 = 0.25, the poles are 0.75 and -0.01 (well damped);
// the velocity lags the truth by about 2 zeta / wn = 20 ms. Why 16 Hz, measured in closed loop
// (computed torque): a knee whose encoder froze mid-sweep at 0.9 rad/s, stopped and held on
// its joint sensor, overshot into over-current at 5 and 8 Hz and was held at 12 to 25 Hz; the
// seated ankle held on its joint sensor against a 1 N m push deflected 1.17 deg at 5 Hz and
// 0.45 deg at 16 Hz, and resisted 1.5 N m at 16 Hz as the same hold on a healthy motor
// encoder does (firmware/estimation/README.md).
// Real-time: fixed-size state, no allocation, noexcept. Header-only.
#include <array>
#include <cmath>
#include <limits>

#include "firmware/control/control_types.h"
#include "firmware/estimation/tracking_observer.h"
#include "firmware/referencing/joint_sensor_geometry.h"
#include "hal/types.h"

namespace llrr::firmware {

class JointSensorEstimator {
 public:
  static constexpr double kDefaultBandwidth_Hz = 16.0;
  static constexpr double kDefaultDamping = 1.0;

  void configure(const JointSensorGeometry& geometry, double bandwidth_Hz = kDefaultBandwidth_Hz,
                 double damping = kDefaultDamping) noexcept {
    geometry_ = geometry;
    for (auto& o : observer_) o.configure(bandwidth_Hz, damping);
    reset();
  }
  void reset() noexcept {
    have_.fill(false);
    last_sample_ns_.fill(0);
  }

  // One cycle at now_ns: corrects each joint with its fresh ok sample, if any, and predicts
  // the others to now. A joint with no ok sample yet is not valid().
  void update(const hal::Feedback& fb, hal::TimeNs now_ns) noexcept {
    if (!geometry_.present) return;
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      const hal::JointFeedback& f = fb.joints[j];
      TrackingObserver& o = observer_[j];
      if (f.fresh && f.joint_sensor_fresh && f.joint_sensor_ok) {
        const double q = joint_sensor_angle_rad(geometry_.joints[j], f.joint_sensor_raw);
        if (!have_[j]) {
          have_[j] = true;
          o.reset(q, 0.0);
        } else {
          // Back to the sample's instant, correct there with the interval since the last one.
          o.predict(-1e-9 * static_cast<double>(predicted_to_ns_[j] - last_sample_ns_[j]));
          const double ts = 1e-9 * static_cast<double>(f.joint_sensor_time_ns - last_sample_ns_[j]);
          if (ts > 0.0) o.update(q, ts);
        }
        last_sample_ns_[j] = f.joint_sensor_time_ns;
        o.predict(1e-9 * static_cast<double>(now_ns - f.joint_sensor_time_ns));
        predicted_to_ns_[j] = now_ns;
      } else if (have_[j]) {
        o.predict(1e-9 * static_cast<double>(now_ns - predicted_to_ns_[j]));
        predicted_to_ns_[j] = now_ns;
      }
    }
  }

  bool valid(std::size_t j) const noexcept { return have_[j]; }
  double q_rad(std::size_t j) const noexcept {
    return have_[j] ? observer_[j].q_rad() : std::numeric_limits<double>::quiet_NaN();
  }
  double qd_rad_s(std::size_t j) const noexcept {
    return have_[j] ? observer_[j].qd_rad_s() : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  JointSensorGeometry geometry_{};
  std::array<TrackingObserver, hal::kJointCount> observer_{};
  std::array<bool, hal::kJointCount> have_{};
  std::array<hal::TimeNs, hal::kJointCount> last_sample_ns_{};
  std::array<hal::TimeNs, hal::kJointCount> predicted_to_ns_{};
};

}  // namespace llrr::firmware
