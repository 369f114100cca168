#pragma once
// Friction feedforward from the paper's model (eq. 18), with the sign smoothed:
//   F(v_c, v_b) = Fc tanh(v_c / eps) + b v_b
// tanh instead of sgn because a discontinuous feedforward chatters around zero speed, where
// the measured velocity is mostly quantisation noise. Callers choose which velocities feed
// the Coulomb (v_c) and viscous (v_b) parts. Header-only, real-time safe.
#include <cmath>

#include "firmware/control/control_types.h"

namespace llrr::firmware {

inline Vec3 friction_compensation_Nm(const Vec3& coulomb_Nm, const Vec3& viscous_Nm_s, double smoothing_rad_s,
                                     const Vec3& v_coulomb_rad_s, const Vec3& v_viscous_rad_s) noexcept {
  Vec3 f;
  for (int j = 0; j < 3; ++j) {
    f[j] = coulomb_Nm[j] * std::tanh(v_coulomb_rad_s[j] / smoothing_rad_s) + viscous_Nm_s[j] * v_viscous_rad_s[j];
  }
  return f;
}

}  // namespace llrr::firmware
