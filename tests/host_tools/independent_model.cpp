#include "independent_model.h"

#include <cmath>

namespace llrr::test {
namespace {

// Absolute angle of link i: theta_1, theta_12, theta_123.
V3 absolute_angles(const V3& q) { return {q[0], q[0] + q[1], q[0] + q[1] + q[2]}; }

// d r_ci / d q_j (planar, x and y): link k (< i) contributes l_k and link i its COM a_i, each
// rotating with every joint at or before it.
std::array<std::array<double, 2>, 3> com_jacobian(const Table2& p, const V3& q, int i) {
  const V3 th = absolute_angles(q);
  std::array<std::array<double, 2>, 3> J{};
  for (int j = 0; j <= i; ++j) {
    for (int k = j; k <= i; ++k) {
      const double len = (k < i) ? p.l_m[k] : p.a_m[k];
      J[j][0] += -len * std::sin(th[k]);
      J[j][1] += len * std::cos(th[k]);
    }
  }
  return J;
}

}  // namespace

M3 mass_matrix(const Table2& p, const V3& q) {
  M3 M{};
  for (int i = 0; i < 3; ++i) {
    const auto J = com_jacobian(p, q, i);
    const double I_c = p.m_kg[i] * p.l_m[i] * p.l_m[i] / 12.0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        M[r][c] += p.m_kg[i] * (J[r][0] * J[c][0] + J[r][1] * J[c][1]);
        // Link i turns with every joint up to i: J_R has ones there.
        if (r <= i && c <= i) M[r][c] += I_c;
      }
    }
  }
  return M;
}

V3 gravity_torque(const Table2& p, const V3& q) {
  V3 G{};
  for (int i = 0; i < 3; ++i) {
    const auto J = com_jacobian(p, q, i);
    for (int j = 0; j < 3; ++j) G[j] += p.m_kg[i] * p.g_m_s2 * J[j][1];
  }
  return G;
}

V3 coriolis_qd(const Table2& p, const V3& q, const V3& qd) {
  constexpr double h = 1e-6;
  std::array<M3, 3> dM{};  // dM[k] = dM/dq_k
  for (int k = 0; k < 3; ++k) {
    V3 qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const M3 Mp = mass_matrix(p, qp), Mm = mass_matrix(p, qm);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) dM[k][r][c] = (Mp[r][c] - Mm[r][c]) / (2.0 * h);
  }
  V3 out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[i] += (dM[k][i][j] - 0.5 * dM[i][j][k]) * qd[j] * qd[k];
  return out;
}

double kinetic_energy_J(const Table2& p, const V3& q, const V3& qd) {
  const M3 M = mass_matrix(p, q);
  double e = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e += 0.5 * qd[r] * M[r][c] * qd[c];
  return e;
}

double potential_energy_J(const Table2& p, const V3& q) {
  const V3 th = absolute_angles(q);
  double y = 0.0, e = 0.0;  // y: height of link i's proximal joint
  for (int i = 0; i < 3; ++i) {
    e += p.m_kg[i] * p.g_m_s2 * (y + p.a_m[i] * std::sin(th[i]));
    y += p.l_m[i] * std::sin(th[i]);
  }
  return e;
}

double bare_drive_steady_speed_rad_s(const Table2& p, double U_V) {
  const double s = U_V >= 0.0 ? 1.0 : -1.0;
  return (p.Kg * p.Km_Nm_A * U_V / p.R_Ohm - s * p.Fc_Nm) / (p.b_Nm_s + p.Kg * p.Kg * p.Km_Nm_A * p.Ke_V_s / p.R_Ohm);
}

}  // namespace llrr::test
