#pragma once
// Joint friction for the coupled chain: Coulomb + viscous while slipping, static friction
// (Karnopp) near zero velocity, decided consistently for all three joints at once.
//
// A joint with |qd| < band is a stick candidate. The solver assumes every candidate is held
// (its acceleration prescribed as -qd / relax_s, which bleeds the residual in-band velocity
// off so a held joint really comes to rest instead of creeping), solves the remaining
// joints, and computes the friction torque each held joint needs. If one needs more than its
// Fs, the joint with the largest excess is released, with kinetic friction Fc opposing the
// motion it would start (the sign of the holding torque it needed), and the system is solved
// again: at most kJointCount releases, so at most four 3x3 solves. Outside the band friction
// is Fc sign(qd) + b qd. Releasing with Fc rather than Fs keeps friction continuous at the
// band edge (no stick-slip limit cycle inside the band). Allocation-free, noexcept.
#include <array>
#include <cstdint>

#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::sim {

struct FrictionSolution {
  Vec3 qdd_rad_s2 = Vec3::Zero();
  Vec3 friction_Nm = Vec3::Zero();  // torque friction applies to each joint (+ = +q direction)
  std::uint8_t held_mask = 0;       // bit j set: joint j held by static friction
};

// Solves M qdd = tau + friction for qdd and friction. `tau_Nm` holds every other generalized
// torque (motor, external, -C qd, -G). M must be symmetric positive definite.
void solve_with_friction(const Mat3& M, const Vec3& tau_Nm, const Vec3& qd_rad_s,
                         const std::array<DriveParams, kJointCount>& drives, double band_rad_s, double relax_s,
                         FrictionSolution& out) noexcept;

}  // namespace llrr::sim
