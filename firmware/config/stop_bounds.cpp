#include "firmware/config/stop_bounds.h"

#include <algorithm>
#include <cmath>

#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {

SoftStopLimits controlled_stop_limits(const sim::RobotParams& model, const SafetyLimits& limits,
                                      const std::array<double, 3>& torque_max_Nm, double margin_rad) {
  SoftStopLimits out;
  out.active = true;
  const sim::RigidModel rigid(model);
  // Worst cases over the box of hard ranges: gravity towards each limit (min/max of the
  // holding torque G), |M_jk|, and the Coriolis quadratic forms' coefficients, by polarisation
  // of C(q, qd) qd at unit velocities: h_kk = c(e_k), h_kl = h_lk = (c(e_k + e_l) - c(e_k) - c(e_l)) / 2.
  std::array<double, 3> g_min{}, g_max{};
  g_min.fill(INFINITY);
  g_max.fill(-INFINITY);
  std::array<std::array<double, 3>, 3> m_abs{};
  std::array<std::array<double, 9>, 3> h_abs{};
  const int n = kStopBoundGridPoints;
  auto at = [&](std::size_t j, int i) {
    const JointSafetyLimits& l = limits.joints[j];
    return l.hard_min_rad + (l.hard_max_rad - l.hard_min_rad) * i / (n - 1);
  };
  const sim::Vec3 e[3] = {sim::Vec3::UnitX(), sim::Vec3::UnitY(), sim::Vec3::UnitZ()};
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      for (int c = 0; c < n; ++c) {
        const sim::Vec3 q(at(0, a), at(1, b), at(2, c));
        const sim::Vec3 g = rigid.gravity(q);
        const sim::Mat3 m = rigid.mass_matrix(q);
        std::array<sim::Vec3, 3> ck{};
        for (std::size_t k = 0; k < 3; ++k) ck[k] = rigid.coriolis_qd(q, e[k]);
        for (std::size_t k = 0; k < 3; ++k) {
          for (std::size_t l = k + 1; l < 3; ++l) {
            const sim::Vec3 ckl = rigid.coriolis_qd(q, e[k] + e[l]);
            for (std::size_t j = 0; j < 3; ++j) {
              const auto J = static_cast<Eigen::Index>(j);
              const double h = std::fabs(0.5 * (ckl[J] - ck[k][J] - ck[l][J]));
              h_abs[j][3 * k + l] = std::fmax(h_abs[j][3 * k + l], h);
              h_abs[j][3 * l + k] = h_abs[j][3 * k + l];
            }
          }
        }
        for (std::size_t j = 0; j < 3; ++j) {
          const auto J = static_cast<Eigen::Index>(j);
          g_min[j] = std::fmin(g_min[j], g[J]);
          g_max[j] = std::fmax(g_max[j], g[J]);
          for (std::size_t k = 0; k < 3; ++k) {
            m_abs[j][k] = std::fmax(m_abs[j][k], std::fabs(m(J, static_cast<Eigen::Index>(k))));
            h_abs[j][4 * k] = std::fmax(h_abs[j][4 * k], std::fabs(ck[k][J]));
          }
        }
      }
    }
  }
  const double up = 1.0 + kStopBoundGridHeadroom;
  for (std::size_t j = 0; j < 3; ++j) {
    const JointSafetyLimits& l = limits.joints[j];
    const sim::DriveParams& d = model.drives[j];
    SoftStopJointBound& b = out.joint[j];
    b.min_rad = l.hard_min_rad + margin_rad;
    b.max_rad = l.hard_max_rad - margin_rad;
    b.brake_time_s = l.brake_time_s;
    b.predict_min_rad = l.hard_min_rad + kStopPredictionSlack_rad;
    b.predict_max_rad = l.hard_max_rad - kStopPredictionSlack_rad;
    double torque = l.current_max_A * d.gear_ratio * d.torque_constant_Nm_A;
    if (std::isfinite(torque_max_Nm[j])) torque = std::fmin(torque, torque_max_Nm[j]);
    // Moving towards max, braking pushes towards min: gravity helps where G > 0 (it pulls
    // towards min) and hurts where G < 0; the worst case is the smallest G, counted only
    // where it hurts (help is never counted on). Towards min, the mirror.
    b.budget_up_Nm = torque - up * std::fmax(0.0, -g_min[j]);
    b.budget_down_Nm = torque - up * std::fmax(0.0, g_max[j]);
    for (std::size_t k = 0; k < 3; ++k) b.inertia_kg_m2[k] = up * m_abs[j][k];
    b.inertia_kg_m2[j] += d.rotor_inertia_kg_m2 * d.gear_ratio * d.gear_ratio;
    for (std::size_t k = 0; k < 9; ++k) b.coriolis_kg_m2[k] = up * h_abs[j][k];
  }
  return out;
}

}  // namespace llrr::firmware
