#pragma once
// What every controller does last: saturate to the supply and report which joints hit it;
// and what it does first: refuse non-finite inputs. Header-only, real-time safe.
#include <algorithm>
#include <cmath>

#include "firmware/control/control_types.h"

namespace llrr::firmware {

inline bool all_finite(const JointState& s, const Reference& r, double dt_s) noexcept {
  return s.q_rad.allFinite() && s.qd_rad_s.allFinite() && s.current_A.allFinite() && s.torque_Nm.allFinite() &&
         r.q_rad.allFinite() && r.qd_rad_s.allFinite() && r.qdd_rad_s2.allFinite() && std::isfinite(dt_s);
}

inline ControlOutput non_finite_output() noexcept {
  ControlOutput out;
  out.non_finite = true;
  return out;
}

// Clamps u to +-supply_V. Also guards against a non-finite intermediate (impossible with
// finite inputs and sane config, but the voltage must never be NaN): it becomes 0 + flag.
inline ControlOutput saturate(const Vec3& u_V, double supply_V) noexcept {
  ControlOutput out;
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (!std::isfinite(u_V[j])) {
      out.voltage_V[j] = 0.0;
      out.non_finite = true;
      continue;
    }
    out.voltage_V[j] = std::clamp(u_V[j], -supply_V, supply_V);
    out.saturated[k] = out.voltage_V[j] != u_V[j];
  }
  return out;
}

}  // namespace llrr::firmware
