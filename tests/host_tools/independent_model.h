#pragma once
// A second, deliberately naive model of the planar 3-link chain and its DC drives, written
// from the physics (COM Jacobians, slender rods, Table 2 of the paper typed in again), so
// the tests do not compare the library with itself. Slow, test-only.
#include <array>

namespace llrr::test {

using V3 = std::array<double, 3>;
using M3 = std::array<V3, 3>;

// Table 2 (Gam et al.), joint order hip, knee, ankle; g along -y.
struct Table2 {
  V3 m_kg{3.2, 3.1, 0.25};
  V3 l_m{0.40, 0.48, 0.33};
  V3 a_m{0.20, 0.24, 0.165};
  double g_m_s2 = 9.81;
  double Fc_Nm = 0.8;
  double b_Nm_s = 1.2;
  double Km_Nm_A = 0.08;
  double Ke_V_s = 0.287;
  double R_Ohm = 1.2;
  double Kg = 19.0;
};

M3 mass_matrix(const Table2& p, const V3& q);
V3 gravity_torque(const Table2& p, const V3& q);
// C(q, qd) qd from Christoffel symbols of a central-difference dM/dq.
V3 coriolis_qd(const Table2& p, const V3& q, const V3& qd);
double kinetic_energy_J(const Table2& p, const V3& q, const V3& qd);
double potential_energy_J(const Table2& p, const V3& q);  // zero at the base height

// Steady speed of a bare drive under a constant voltage U (|U| above breakaway):
// Kg Km (U - Ke Kg w)/R = Fc sgn(w) + b w.
double bare_drive_steady_speed_rad_s(const Table2& p, double U_V);

}  // namespace llrr::test
