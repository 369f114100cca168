#include "sim/dynamics/rigid_model.h"

#include <cmath>

namespace llrr::sim {
namespace {

// Everything trigonometric the closed form needs, from three sincos calls: the relative
// angles' sines and cosines follow from the absolute ones by the difference formulas,
// which keeps the hot path at three transcendental evaluations.
struct Trig {
  double s1, c1, s12, c12, s123, c123;  // absolute link angles phi1, phi2, phi3
  double s2, c2, s3, c3, s23, c23;      // relative angles q2, q3, q2 + q3
};

inline Trig make_trig(const Vec3& q) noexcept {
  Trig t{};
  const double phi2 = q[0] + q[1];
  const double phi3 = phi2 + q[2];
  t.s1 = std::sin(q[0]);
  t.c1 = std::cos(q[0]);
  t.s12 = std::sin(phi2);
  t.c12 = std::cos(phi2);
  t.s123 = std::sin(phi3);
  t.c123 = std::cos(phi3);
  // q2 = phi2 - phi1, q3 = phi3 - phi2, q2 + q3 = phi3 - phi1.
  t.s2 = t.s12 * t.c1 - t.c12 * t.s1;
  t.c2 = t.c12 * t.c1 + t.s12 * t.s1;
  t.s3 = t.s123 * t.c12 - t.c123 * t.s12;
  t.c3 = t.c123 * t.c12 + t.s123 * t.s12;
  t.s23 = t.s123 * t.c1 - t.c123 * t.s1;
  t.c23 = t.c123 * t.c1 + t.s123 * t.s1;
  return t;
}

}  // namespace

RigidModel::RigidModel(const RobotParams& params) : params_(params) {
  const auto& L = params_.links;
  const double m1 = L[0].mass_kg, m2 = L[1].mass_kg, m3 = L[2].mass_kg;
  const double l1 = L[0].length_m, l2 = L[1].length_m;
  const double a1 = L[0].com_m, a2 = L[1].com_m, a3 = L[2].com_m;
  const double i1 = link_inertia_com_kg_m2(L[0]), i2 = link_inertia_com_kg_m2(L[1]),
               i3 = link_inertia_com_kg_m2(L[2]);
  d11_ = m1 * a1 * a1 + i1 + (m2 + m3) * l1 * l1;
  d22_ = m2 * a2 * a2 + i2 + m3 * l2 * l2;
  d33_ = m3 * a3 * a3 + i3;
  d12_ = (m2 * a2 + m3 * l2) * l1;
  d13_ = m3 * a3 * l1;
  d23_ = m3 * a3 * l2;
  h1_ = m1 * a1 + (m2 + m3) * l1;
  h2_ = m2 * a2 + m3 * l2;
  h3_ = m3 * a3;
  gx_m_s2_ = params_.gravity_m_s2[0];
  gy_m_s2_ = params_.gravity_m_s2[1];
}

// M = T^T Ma T with Ma_jk = D_jk cos(phi_j - phi_k) and T the lower-triangular matrix of
// ones (phi = T q): M_ij is the sum of Ma_ab over a >= i, b >= j.
Mat3 RigidModel::mass_matrix(const Vec3& q_rad) const noexcept {
  const Trig t = make_trig(q_rad);
  const double e12 = d12_ * t.c2, e13 = d13_ * t.c23, e23 = d23_ * t.c3;
  Mat3 M;
  M(2, 2) = d33_;
  M(1, 2) = d33_ + e23;
  M(1, 1) = d22_ + d33_ + 2.0 * e23;
  M(0, 2) = d33_ + e23 + e13;
  M(0, 1) = d22_ + d33_ + 2.0 * e23 + e12 + e13;
  M(0, 0) = d11_ + d22_ + d33_ + 2.0 * (e12 + e13 + e23);
  M(2, 1) = M(1, 2);
  M(2, 0) = M(0, 2);
  M(1, 0) = M(0, 1);
  return M;
}

Vec3 RigidModel::coriolis_qd(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept {
  RigidTerms r;
  compute(q_rad, qd_rad_s, r);
  return r.C_qd;
}

Vec3 RigidModel::gravity(const Vec3& q_rad) const noexcept {
  RigidTerms r;
  compute(q_rad, Vec3::Zero(), r);
  return r.G;
}

void RigidModel::compute(const Vec3& q_rad, const Vec3& qd_rad_s, RigidTerms& out) const noexcept {
  const Trig t = make_trig(q_rad);
  const double e12 = d12_ * t.c2, e13 = d13_ * t.c23, e23 = d23_ * t.c3;
  Mat3& M = out.M;
  M(2, 2) = d33_;
  M(1, 2) = d33_ + e23;
  M(1, 1) = d22_ + d33_ + 2.0 * e23;
  M(0, 2) = d33_ + e23 + e13;
  M(0, 1) = d22_ + d33_ + 2.0 * e23 + e12 + e13;
  M(0, 0) = d11_ + d22_ + d33_ + 2.0 * (e12 + e13 + e23);
  M(2, 1) = M(1, 2);
  M(2, 0) = M(0, 2);
  M(1, 0) = M(0, 1);

  // Velocity terms in absolute coordinates, h_j = sum_k D_jk sin(phi_j - phi_k) w_k^2, then
  // mapped back with T^T (C qd = T^T h). Only squares of absolute rates appear: the
  // "Coriolis" products of relative rates are hidden in w_k = qd_1 + ... + qd_k.
  const double w1 = qd_rad_s[0];
  const double w2 = w1 + qd_rad_s[1];
  const double w3 = w2 + qd_rad_s[2];
  const double w1s = w1 * w1, w2s = w2 * w2, w3s = w3 * w3;
  const double f12 = d12_ * t.s2, f13 = d13_ * t.s23, f23 = d23_ * t.s3;
  const double hv1 = -f12 * w2s - f13 * w3s;
  const double hv2 = f12 * w1s - f23 * w3s;
  const double hv3 = f13 * w1s + f23 * w2s;
  out.C_qd[2] = hv3;
  out.C_qd[1] = hv2 + hv3;
  out.C_qd[0] = hv1 + hv2 + hv3;

  // dV/dphi_j for V = -sum_j h_j (g_x cos phi_j + g_y sin phi_j), mapped with T^T.
  const double g1 = h1_ * (gx_m_s2_ * t.s1 - gy_m_s2_ * t.c1);
  const double g2 = h2_ * (gx_m_s2_ * t.s12 - gy_m_s2_ * t.c12);
  const double g3 = h3_ * (gx_m_s2_ * t.s123 - gy_m_s2_ * t.c123);
  out.G[2] = g3;
  out.G[1] = g2 + g3;
  out.G[0] = g1 + g2 + g3;
}

// dM/dq_k for k = 2, 3 (M does not depend on q1), contracted with qd.
Mat3 RigidModel::mass_matrix_dot(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept {
  const Trig t = make_trig(q_rad);
  const double f12 = d12_ * t.s2, f13 = d13_ * t.s23, f23 = d23_ * t.s3;
  const double v2 = qd_rad_s[1], v3 = qd_rad_s[2];
  // d(e12)/dt = -f12 v2, d(e13)/dt = -f13 (v2 + v3), d(e23)/dt = -f23 v3.
  const double de12 = -f12 * v2, de13 = -f13 * (v2 + v3), de23 = -f23 * v3;
  Mat3 Md;
  Md(2, 2) = 0.0;
  Md(1, 2) = de23;
  Md(1, 1) = 2.0 * de23;
  Md(0, 2) = de23 + de13;
  Md(0, 1) = 2.0 * de23 + de12 + de13;
  Md(0, 0) = 2.0 * (de12 + de13 + de23);
  Md(2, 1) = Md(1, 2);
  Md(2, 0) = Md(0, 2);
  Md(1, 0) = Md(0, 1);
  return Md;
}

// Christoffel form C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k. With
// A = [dM/dq_1 qd, dM/dq_2 qd, dM/dq_3 qd] this is C = (Mdot + A - A^T) / 2, so that
// Mdot - 2C = A^T - A is skew-symmetric by construction.
Mat3 RigidModel::coriolis_matrix(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept {
  const Trig t = make_trig(q_rad);
  const double f12 = d12_ * t.s2, f13 = d13_ * t.s23, f23 = d23_ * t.s3;
  Mat3 dM2;  // dM/dq2
  dM2 << -2.0 * (f12 + f13), -(f12 + f13), -f13,  //
      -(f12 + f13), 0.0, 0.0,                     //
      -f13, 0.0, 0.0;
  Mat3 dM3;  // dM/dq3
  dM3 << -2.0 * (f13 + f23), -(f13 + 2.0 * f23), -(f13 + f23),  //
      -(f13 + 2.0 * f23), -2.0 * f23, -f23,                     //
      -(f13 + f23), -f23, 0.0;
  const Mat3 Md = dM2 * qd_rad_s[1] + dM3 * qd_rad_s[2];
  Mat3 A;
  A.col(0).setZero();
  A.col(1) = dM2 * qd_rad_s;
  A.col(2) = dM3 * qd_rad_s;
  return 0.5 * (Md + A - A.transpose());
}

double RigidModel::kinetic_energy_J(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept {
  return 0.5 * qd_rad_s.dot(mass_matrix(q_rad) * qd_rad_s);
}

double RigidModel::potential_energy_J(const Vec3& q_rad) const noexcept {
  const Trig t = make_trig(q_rad);
  return -(h1_ * (gx_m_s2_ * t.c1 + gy_m_s2_ * t.s1) + h2_ * (gx_m_s2_ * t.c12 + gy_m_s2_ * t.s12) +
           h3_ * (gx_m_s2_ * t.c123 + gy_m_s2_ * t.s123));
}

}  // namespace llrr::sim
