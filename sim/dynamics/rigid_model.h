#pragma once
// Closed-form rigid-body dynamics of the planar 3-link chain (the fast path):
//   M(q) qdd + C(q, qd) qd + G(q) = tau
// Links only: no rotor inertia, no friction (those belong to the drives, see plant.h).
#include <Eigen/Core>

#include "sim/params/robot_params.h"

namespace llrr::sim {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

struct RigidTerms {
  Mat3 M;     // joint-space inertia, kg m^2
  Vec3 C_qd;  // Coriolis and centrifugal torques C(q, qd) qd, N m
  Vec3 G;     // gravity torques, N m
};

// Constant model (precomputed products of the parameters) + pure functions of (q, qd).
// All methods are allocation-free and safe in the real-time context.
class RigidModel {
 public:
  explicit RigidModel(const RobotParams& params);

  Mat3 mass_matrix(const Vec3& q_rad) const noexcept;
  Vec3 coriolis_qd(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept;
  Mat3 coriolis_matrix(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept;  // Christoffel form
  Mat3 mass_matrix_dot(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept;
  Vec3 gravity(const Vec3& q_rad) const noexcept;
  // All three at once, sharing the trigonometry (what the plant and controllers use).
  void compute(const Vec3& q_rad, const Vec3& qd_rad_s, RigidTerms& out) const noexcept;

  double kinetic_energy_J(const Vec3& q_rad, const Vec3& qd_rad_s) const noexcept;
  double potential_energy_J(const Vec3& q_rad) const noexcept;  // zero at the base origin height

  const RobotParams& params() const noexcept { return params_; }

 private:
  RobotParams params_;
  // Precomputed parameter products (derivation in sim/README.md). In absolute link angles
  // phi_j = q_1 + ... + q_j the kinetic energy is 1/2 sum_jk D_jk cos(phi_j - phi_k) phid_j phid_k:
  double d11_ = 0.0;  // m1 a1^2 + I1 + (m2 + m3) l1^2
  double d22_ = 0.0;  // m2 a2^2 + I2 + m3 l2^2
  double d33_ = 0.0;  // m3 a3^2 + I3
  double d12_ = 0.0;  // (m2 a2 + m3 l2) l1, multiplies cos q2
  double d13_ = 0.0;  // m3 a3 l1, multiplies cos(q2 + q3)
  double d23_ = 0.0;  // m3 a3 l2, multiplies cos q3
  // First mass moments about each joint of everything distal (gravity levers), kg m.
  double h1_ = 0.0;  // m1 a1 + (m2 + m3) l1
  double h2_ = 0.0;  // m2 a2 + m3 l2
  double h3_ = 0.0;  // m3 a3
  double gx_m_s2_ = 0.0;
  double gy_m_s2_ = 0.0;
};

}  // namespace llrr::sim
