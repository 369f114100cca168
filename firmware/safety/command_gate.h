#pragma once
// The last step before the write: the one place where a controller output becomes a drive
// command, so a NaN or a blocked verdict can never reach a drive as a duty.
#include "firmware/control/control_types.h"
#include "firmware/safety/supervisor.h"
#include "hal/types.h"

namespace llrr::firmware {

// Real-time. Duty = U / supply_V clamped to [-1, 1] when the verdict allows output, the joint
// is enabled and U and supply_V are finite (supply_V > 0); otherwise 0 (shorted terminals).
// Each joint's enable bit is verdict.drives_enabled && verdict.joint_enabled[j].
hal::Command make_command(const SupervisorVerdict& verdict, const ControlOutput& output,
                          double supply_V) noexcept;

}  // namespace llrr::firmware
