#pragma once
// The patient's passive joint torque: stiffness rising steeply towards the ends of the range
// of motion, double-exponential in the manner of Riener and Edrich (1999), plus viscous
// damping:
//   tau = E [e((rom_min - q) / w) - e((q - rom_max) / w)] - d qd
// where e(a) = exp(a) - exp(-kPassiveCutoffWidths) for a > -kPassiveCutoffWidths (0 below),
// continued along its tangent beyond a = kPassiveCapWidths. E is the torque at a ROM end,
// w the angle over which it grows e-fold. Allocation-free, noexcept.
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
// Beyond this many widths outside the ROM the torque grows linearly (stiffness E e^4 / w):
// bounded, finite for any angle, and the end stops take over long before.
inline constexpr double kPassiveCapWidths = 4.0;

double passive_torque_Nm(const PassiveJointParams& p, double q_rad, double qd_rad_s) noexcept;

}  // namespace llrr::sim
