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
  // Real-time, never blocks, never throws, no allocation. dt_s is the measured period
  // (already clamped). Output voltages are saturated to +-supply_V with anti-windup.
  // Contract on bad input: if any of state, ref or dt_s is non-finite, the output is zero
  // volts with ControlOutput::non_finite set and the controller's state is left untouched;
  // the safety supervisor turns that into a fault. The output is otherwise always finite.
  virtual ControlOutput update(const JointState& state, const Reference& ref, double dt_s) noexcept = 0;
  // Real-time. The end of a session: from now on the robot leads, not the patient (a
  // compliant controller stiffens to full guidance); the others are unchanged.
  virtual void lead_fully() noexcept {}
  // Real-time. How much the robot leads this cycle, in [0, 1]: the guidance level a compliant
  // controller used in its last update() (1 = full guidance). The safety supervisor widens
  // the tracking-error limit towards the board's corridor as it falls (firmware/safety/
  // README.md, fault 13). A controller that always leads (PID, computed torque) says 1.
  virtual double guidance_fraction() const noexcept { return 1.0; }
};

}  // namespace llrr::firmware
