#pragma once
// What every controller does last: limit the output to the supply and to the joint's torque
// cap, and report which joints hit a limit; and what it does first: refuse non-finite inputs
// and cap the reference acceleration it feeds forward. Header-only, real-time safe.
//
// The torque cap (joint side, N m) becomes a voltage window through the board's drive model.
// The cap's motor current is i_cap = tau_max / (Kg Km). Over one cycle dt the winding is an R-L
// circuit driven by U - Ke Kg qd, so from the measured current i the current at the end of the
// cycle is (exactly, for a constant back-EMF)
//   i' = i_ss + (i - i_ss) e^(-dt R / L),   i_ss = (U - Ke Kg qd) / R,
// and |i'| <= i_cap holds for U within
//   Ke Kg qd + R (+-i_cap - i e^(-dt R/L)) / (1 - e^(-dt R/L)),
// which the output is clamped to, and then to +-supply. Far below the cap this leaves the
// voltage a step needs to build current quickly (2.7 x the steady R i_cap on the paper's
// drives at 1 kHz); at the cap it narrows to the steady window Ke Kg qd +- R i_cap. It bounds
// the current whatever the controller computed, a braking current at speed included; the
// supervisor's over-current check (current_max_A) stays the backstop.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "firmware/control/control_types.h"
#include "firmware/control/drive_model.h"

namespace llrr::firmware {

// Per-joint caps on what a controller may ask (hip, knee, ankle); infinity = no cap.
struct OutputCaps {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  std::array<double, 3> torque_max_Nm{kNone, kNone, kNone};            // joint side
  std::array<double, 3> acceleration_max_rad_s2{kNone, kNone, kNone};  // fed-forward reference
};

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

// The one output stage every controller goes through: the supply, the torque caps (through
// the drive model) and the acceleration caps.
class OutputStage {
 public:
  OutputStage() noexcept = default;
  explicit OutputStage(double supply_V) noexcept : supply_V_(supply_V) {}
  // `drive` is only read where a torque cap is finite (a controller without a model, the PID,
  // gets the robot's drives from the factory).
  OutputStage(double supply_V, const OutputCaps& caps, const DriveModel& drive) noexcept
      : supply_V_(supply_V), caps_(caps), drive_(drive) {
    for (int j = 0; j < 3; ++j) {
      const auto k = static_cast<std::size_t>(j);
      current_cap_A_[j] = std::isfinite(caps.torque_max_Nm[k]) && drive.torque_per_amp_Nm_A[j] > 0.0
                              ? caps.torque_max_Nm[k] / drive.torque_per_amp_Nm_A[j]
                              : OutputCaps::kNone;
    }
  }

  double supply_V() const noexcept { return supply_V_; }
  const OutputCaps& caps() const noexcept { return caps_; }
  // The motor current the torque cap allows (infinity: no cap).
  double current_cap_A(int joint) const noexcept { return current_cap_A_[joint]; }

  // The reference a controller feeds forward: its acceleration capped per joint.
  Reference capped(const Reference& ref) const noexcept {
    Reference r = ref;
    for (int j = 0; j < 3; ++j) {
      const double a = caps_.acceleration_max_rad_s2[static_cast<std::size_t>(j)];
      r.qdd_rad_s2[j] = std::clamp(ref.qdd_rad_s2[j], -a, a);
    }
    return r;
  }

  // u (model sign) limited to the torque cap's window at the measured speed and current
  // (state.qd_rad_s, state.current_A) over the cycle dt_s (dt_s <= 0: the steady window), then
  // to the supply. saturated[j]: either limit acted (the controllers' anti-windup keys on it);
  // torque_capped[j]: the torque cap's window did.
  ControlOutput apply(const Vec3& u_V, const JointState& state, double dt_s) const noexcept {
    ControlOutput out = saturate(u_V, supply_V_);
    if (out.non_finite) return out;
    for (int j = 0; j < 3; ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (!std::isfinite(current_cap_A_[j])) continue;
      const double r = drive_.resistance_Ohm[j];
      const double emf = drive_.back_emf_V_s[j] * drive_.gear_ratio[j] * state.qd_rad_s[j];
      const double l = drive_.inductance_H[j];
      // e^(-dt R/L): 0 without inductance or without a step (the steady window).
      const double decay = dt_s > 0.0 && l > 0.0 ? std::exp(-dt_s * r / l) : 0.0;
      const double i = decay > 0.0 ? state.current_A[j] : 0.0;
      const double gain = r / (1.0 - decay);
      // Both ends within the supply, so the window is never empty (at a speed whose
      // back-EMF exceeds the supply it collapses onto the supply rail).
      const double lo = std::clamp(emf + gain * (-current_cap_A_[j] - i * decay), -supply_V_, supply_V_);
      const double hi = std::clamp(emf + gain * (current_cap_A_[j] - i * decay), -supply_V_, supply_V_);
      const double v = std::clamp(u_V[j], std::min(lo, hi), std::max(lo, hi));
      if (!std::isfinite(v)) {
        out.voltage_V[j] = 0.0;
        out.non_finite = true;
        continue;
      }
      out.torque_capped[k] = v != std::clamp(u_V[j], -supply_V_, supply_V_);
      out.voltage_V[j] = v;
      out.saturated[k] = v != u_V[j];
    }
    return out;
  }

 private:
  double supply_V_ = 24.0;
  OutputCaps caps_{};
  DriveModel drive_{};
  Vec3 current_cap_A_ = Vec3::Constant(OutputCaps::kNone);
};

}  // namespace llrr::firmware
