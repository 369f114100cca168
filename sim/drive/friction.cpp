#include "sim/drive/friction.h"

#include <cmath>

#include "sim/dynamics/spd_solve.h"

namespace llrr::sim {
namespace {

enum class Mode : std::uint8_t { kSlip, kHeld, kBreaking };

inline double sign(double x) noexcept { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

}  // namespace

void solve_with_friction(const Mat3& M, const Vec3& tau_Nm, const Vec3& qd_rad_s,
                         const std::array<DriveParams, kJointCount>& drives, double band_rad_s, double relax_s,
                         FrictionSolution& out) noexcept {
  // Common case, every joint slipping: one solve, no stick bookkeeping.
  if (std::fabs(qd_rad_s[0]) >= band_rad_s && std::fabs(qd_rad_s[1]) >= band_rad_s &&
      std::fabs(qd_rad_s[2]) >= band_rad_s) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      const DriveParams& d = drives[static_cast<std::size_t>(j)];
      out.friction_Nm[j] = -(d.coulomb_friction_Nm * sign(qd_rad_s[j]) + d.viscous_friction_Nm_s * qd_rad_s[j]);
    }
    out.qdd_rad_s2 = solve_spd3(M, tau_Nm + out.friction_Nm);
    out.held_mask = 0;
    return;
  }
  std::array<Mode, kJointCount> mode{};
  std::array<double, kJointCount> break_sign{};
  Vec3 target = Vec3::Zero();
  for (Eigen::Index j = 0; j < 3; ++j) {
    const auto u = static_cast<std::size_t>(j);
    mode[u] = std::fabs(qd_rad_s[j]) < band_rad_s ? Mode::kHeld : Mode::kSlip;
    target[j] = -qd_rad_s[j] / relax_s;
  }
  Vec3 kinetic = Vec3::Zero();
  for (;;) {
    Mat3 A = M;
    Vec3 rhs = tau_Nm;
    bool any_held = false;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const DriveParams& d = drives[u];
      if (mode[u] == Mode::kSlip) {
        kinetic[j] = -(d.coulomb_friction_Nm * sign(qd_rad_s[j]) + d.viscous_friction_Nm_s * qd_rad_s[j]);
      } else if (mode[u] == Mode::kBreaking) {
        kinetic[j] = d.coulomb_friction_Nm * break_sign[u] - d.viscous_friction_Nm_s * qd_rad_s[j];
      } else {
        kinetic[j] = 0.0;
        any_held = true;
      }
      rhs[j] += kinetic[j];
    }
    // Held joints have known accelerations: move them to the right-hand side and replace
    // their rows and columns by the identity (the reduced matrix stays SPD).
    for (Eigen::Index j = 0; j < 3; ++j) {
      if (mode[static_cast<std::size_t>(j)] == Mode::kHeld) rhs -= M.col(j) * target[j];
    }
    for (Eigen::Index j = 0; j < 3; ++j) {
      if (mode[static_cast<std::size_t>(j)] != Mode::kHeld) continue;
      A.row(j).setZero();
      A.col(j).setZero();
      A(j, j) = 1.0;
      rhs[j] = target[j];
    }
    out.qdd_rad_s2 = solve_spd3(A, rhs);
    out.friction_Nm = kinetic;
    out.held_mask = 0;
    if (!any_held) return;

    const Vec3 hold = M * out.qdd_rad_s2 - tau_Nm;  // friction the held joints need
    Eigen::Index worst = -1;
    double worst_excess = 0.0;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (mode[u] != Mode::kHeld) continue;
      out.friction_Nm[j] = hold[j];
      out.held_mask = static_cast<std::uint8_t>(out.held_mask | (1u << u));
      const double excess = std::fabs(hold[j]) - drives[u].static_friction_Nm;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = j;
      }
    }
    if (worst < 0) return;
    const auto w = static_cast<std::size_t>(worst);
    mode[w] = Mode::kBreaking;
    break_sign[w] = sign(hold[worst]);
  }
}

}  // namespace llrr::sim
