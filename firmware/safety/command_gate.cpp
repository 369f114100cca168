#include "firmware/safety/command_gate.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {

hal::Command make_command(const SupervisorVerdict& verdict, const ControlOutput& output,
                          double supply_V) noexcept {
  hal::Command cmd;
  const bool pass = verdict.output_allowed && verdict.drives_enabled && std::isfinite(supply_V) &&
                    supply_V > 0.0;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const double u_V = output.voltage_V[static_cast<Eigen::Index>(j)];
    const bool on = verdict.drives_enabled && verdict.joint_enabled[j];
    const double duty = pass && on && std::isfinite(u_V) ? std::clamp(u_V / supply_V, -1.0, 1.0) : 0.0;
    cmd.joints[j].duty = static_cast<float>(duty);
    cmd.joints[j].enable = on;
  }
  return cmd;
}

}  // namespace llrr::firmware
