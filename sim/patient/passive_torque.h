#pragma once
// The patient's passive joint torque: stiffness rising steeply towards the ends of the range
// of motion, double-exponential in the manner of Riener and Edrich (1999), plus viscous
// damping:
//   tau = E [e((rom_min - q) / w) - e((q - rom_max) / w)] - d qd
// where e(a) = exp(a) - exp(-kPassiveCutoffWidths) for a > -kPassiveCutoffWidths (0 below),
// continued along its tangent beyond a = kPassiveCapWidths. E is the torque at a ROM end,
// w the angle over which it grows e-fold. Allocation-free, noexcept.
#include <cmath>

namespace llrr::sim {

struct PassiveJointParams {
  double rom_min_rad = -3.0;
  double rom_max_rad = 3.0;
  double edge_torque_Nm = 2.0;    // torque at the ROM end
  double edge_width_rad = 0.087;  // it grows e-fold per this angle beyond the end
  double damping_Nm_s_rad = 0.1;
};

// Farther than this many widths inside the ROM an edge's term is dropped (e^-8 = 3.4e-4 of E,
// shifted so the torque stays continuous): exp is only evaluated near the edges.
inline constexpr double kPassiveCutoffWidths = 8.0;
inline constexpr double kPassiveCutoffValue = 3.3546262790251185e-04;  // exp(-8), tested
// Beyond this many widths outside the ROM the torque grows linearly (stiffness E e^4 / w):
// bounded, finite for any angle, and the end stops take over long before.
inline constexpr double kPassiveCapWidths = 4.0;
inline constexpr double kPassiveCapValue = 54.598150033144236;  // exp(4), tested

// e(a) of the header comment: a = how many widths the joint is beyond the edge (< 0 inside).
inline double passive_edge_term(double a) noexcept {
  if (a <= -kPassiveCutoffWidths) return 0.0;
  if (a <= kPassiveCapWidths) return std::exp(a) - kPassiveCutoffValue;
  return kPassiveCapValue * (1.0 + (a - kPassiveCapWidths)) - kPassiveCutoffValue;
}

// Inline: called in every RK4 stage for every joint. `inv_width` = 1 / edge_width_rad, which
// the plant computes once (a division costs as much as the rest of the function).
inline double passive_torque_Nm(const PassiveJointParams& p, double inv_width, double q_rad, double qd_rad_s) noexcept {
  const double inv_w = inv_width;
  const double lower = passive_edge_term((p.rom_min_rad - q_rad) * inv_w);
  const double upper = passive_edge_term((q_rad - p.rom_max_rad) * inv_w);
  return p.edge_torque_Nm * (lower - upper) - p.damping_Nm_s_rad * qd_rad_s;
}

inline double passive_torque_Nm(const PassiveJointParams& p, double q_rad, double qd_rad_s) noexcept {
  return passive_torque_Nm(p, 1.0 / p.edge_width_rad, q_rad, qd_rad_s);
}

}  // namespace llrr::sim
