#pragma once
#include "firmware/control/control_types.h"

namespace llrr::firmware {

// A joint-space controller: reference + estimated state -> motor voltages.
// One virtual call per cycle is cheap; implementations hold fixed-size state only.
class JointController {
 public:
  virtual ~JointController() = default;
  virtual const char* name() const noexcept = 0;
  // Real-time. Clears integrators and filters so the next update() starts bumpless at `state`.
  virtual void reset(const JointState& state) noexcept = 0;
  // Real-time, never blocks, never throws. dt_s is the measured period (already clamped).
  // Output voltages are saturated to +-supply_V with anti-windup; may be non-finite only if
  // inputs were, which the safety supervisor catches.
  virtual ControlOutput update(const JointState& state, const Reference& ref, double dt_s) noexcept = 0;
};

}  // namespace llrr::firmware
