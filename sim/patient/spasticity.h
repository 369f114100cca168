#pragma once
// Spasticity: a velocity-dependent resistance to stretch (Lance 1980) that "catches" when
// the stretch speed exceeds a threshold (the Tardieu idea: a catch at fast stretch, none at
// slow) and releases once the speed has stayed below the threshold for release_s.
//   caught:      tau = -sgn(stretch) min(gain * stretch speed, catch_torque_max)
//   not caught:  tau = 0
// The caught flag is a hybrid state updated once per plant step (never inside the RK4
// stages, so within a step the torque is a smooth function of the state).
#include <cmath>
#include <cstdint>

namespace llrr::sim {

enum class StretchDirection : std::int8_t {
  kDecreasing = -1,  // the muscle stretches as the model angle decreases
  kBoth = 0,
  kIncreasing = 1,
};

struct SpasticityParams {
  bool present = false;
  double threshold_rad_s = 1.0;  // a catch starts above this stretch speed
  double gain_Nm_s_rad = 3.0;    // velocity-dependent resistance while caught
  double catch_torque_max_Nm = 15.0;
  double release_s = 0.3;        // the catch releases after this time below threshold
  StretchDirection stretch = StretchDirection::kBoth;
};

struct SpasticityState {
  bool caught = false;
  std::int64_t below_steps = 0;  // consecutive steps below threshold while caught
  std::uint32_t catches = 0;     // catches since reset
};

// Speed of stretch (positive while the muscle lengthens).
inline double stretch_speed_rad_s(const SpasticityParams& p, double qd_rad_s) noexcept {
  switch (p.stretch) {
    case StretchDirection::kIncreasing: return qd_rad_s;
    case StretchDirection::kDecreasing: return -qd_rad_s;
    case StretchDirection::kBoth: break;
  }
  return std::fabs(qd_rad_s);
}

inline double spastic_torque_Nm(const SpasticityParams& p, bool caught, double qd_rad_s) noexcept {
  if (!caught) return 0.0;
  const double s = stretch_speed_rad_s(p, qd_rad_s);
  if (!(s > 0.0)) return 0.0;
  const double g = p.gain_Nm_s_rad * s;
  const double tau = g < p.catch_torque_max_Nm ? g : p.catch_torque_max_Nm;
  return qd_rad_s > 0.0 ? -tau : tau;  // always against the motion that stretches
}

// One step of the catch/release state machine, after the step, at the new velocity.
// `release_steps` = release_s expressed in plant steps (rounded up).
inline void update_spasticity(const SpasticityParams& p, std::int64_t release_steps, double qd_rad_s,
                              SpasticityState& s) noexcept {
  if (stretch_speed_rad_s(p, qd_rad_s) > p.threshold_rad_s) {
    if (!s.caught) ++s.catches;
    s.caught = true;
    s.below_steps = 0;
  } else if (s.caught && ++s.below_steps >= release_steps) {
    s.caught = false;
    s.below_steps = 0;
  }
}

}  // namespace llrr::sim
