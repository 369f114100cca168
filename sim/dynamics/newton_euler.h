#pragma once
// The second, generic formulation of the rigid-body dynamics, used to cross-check the closed
// form in rigid_model.h. It knows nothing of the closed form's structure: it builds the
// chain from the paper's D-H table (Table 1: alpha_i = 0, a_i = l_i, d_i = 0, theta_i = q_i)
// as 4x4 homogeneous transforms in 3-D, places each rod's COM and 3x3 inertia tensor
// (I_c diag(0, 1, 1) in the link frame, I_c = link_inertia_com_kg_m2(), a slender rod's
// m l^2 / 12 by default), and runs
//   - recursive Newton-Euler inverse dynamics (RNEA), in the base frame, and
//   - the Jacobian form of the inertia matrix, M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i
//     (what the composite-rigid-body algorithm computes, here summed link by link).
// Slow compared with the closed form; not for the real-time path.
#include <Eigen/Core>

#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::sim::generic {

using Vec3d = Eigen::Vector3d;

// Joint torques tau = M(q) qdd + C(q, qd) qd + G(q) for gravity vector g (base frame, 3-D;
// the plant's gravity_m_s2 is (g_x, g_y, 0)).
Vec3 inverse_dynamics(const RobotParams& params, const Vec3d& gravity_m_s2, const Vec3& q_rad,
                      const Vec3& qd_rad_s, const Vec3& qdd_rad_s2);

// The parts of inverse_dynamics: C qd (g = 0, qdd = 0) and G (qd = 0, qdd = 0).
Vec3 coriolis_qd(const RobotParams& params, const Vec3& q_rad, const Vec3& qd_rad_s);
Vec3 gravity(const RobotParams& params, const Vec3& q_rad);  // uses params.gravity_m_s2

// Inertia matrix from the link Jacobians (independent of the RNEA).
Mat3 mass_matrix(const RobotParams& params, const Vec3& q_rad);
// Inertia matrix column by column from the RNEA (qd = 0, g = 0, qdd = e_j).
Mat3 mass_matrix_rnea(const RobotParams& params, const Vec3& q_rad);

// Kinetic energy summed link by link: 1/2 m v_c^2 + 1/2 w^T I w.
double kinetic_energy_J(const RobotParams& params, const Vec3& q_rad, const Vec3& qd_rad_s);

}  // namespace llrr::sim::generic
