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
  // Real-time: true once the motion (or the soft stop) is over and the reference is constant.
  virtual bool finished(double t_s) const noexcept = 0;
};

}  // namespace llrr::firmware
