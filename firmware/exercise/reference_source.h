#pragma once
#include "firmware/control/control_types.h"

namespace llrr::firmware {

// Something that produces the reference each cycle (an exercise, a hold, a soft stop).
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  // Real-time: the reference at time t_s since the source was started.
  virtual Reference sample(double t_s) noexcept = 0;
  // Real-time: begin a soft stop at t_s (decelerate smoothly to a hold at the reached pose).
  virtual void request_stop(double t_s) noexcept = 0;
  // Real-time: the same, but braking from the *measured* state rather than the reference's
  // (a protective stop: when the limb does not follow, e.g. a patient resisting, the stop
  // must not keep pushing along the exercise towards where the limb should have been).
  virtual void request_stop_from(double t_s, const Vec3& q_rad, const Vec3& qd_rad_s) noexcept = 0;
  // Real-time: true once the motion (or the soft stop) is over and the reference is constant.
  virtual bool finished(double t_s) const noexcept = 0;
  // Real-time, before t = 0: begin from this (measured, held) pose instead of the one the
  // source was planned from, keeping the plan's timing; the default ignores it.
  virtual void restart_from(const Vec3& /*q_rad*/) noexcept {}
};

}  // namespace llrr::firmware
