#pragma once
// The paper's DC motor + gearbox model (eqs. 20-23), per joint, as the controllers invert it:
//   tau_joint = Kg Km i,   U = R i + L di/dt + Ke Kg qd.
// Header-only, real-time safe.
#include "firmware/control/control_types.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

struct DriveModel {
  Vec3 resistance_Ohm = Vec3::Zero();
  Vec3 inductance_H = Vec3::Zero();
  Vec3 back_emf_V_s = Vec3::Zero();     // Ke, per rad/s of the rotor
  Vec3 torque_per_amp_Nm_A = Vec3::Zero();  // Kg Km: joint torque per motor amp
  Vec3 gear_ratio = Vec3::Zero();
  Vec3 reflected_inertia_kg_m2 = Vec3::Zero();  // Kg^2 Im, adds to M's diagonal
  Vec3 coulomb_Nm = Vec3::Zero();
  Vec3 viscous_Nm_s = Vec3::Zero();

  static DriveModel from(const llrr::sim::RobotParams& p) noexcept {
    DriveModel d;
    for (int j = 0; j < 3; ++j) {
      const auto& dp = p.drives[static_cast<std::size_t>(j)];
      d.resistance_Ohm[j] = dp.resistance_Ohm;
      d.inductance_H[j] = dp.inductance_H;
      d.back_emf_V_s[j] = dp.back_emf_V_s;
      d.torque_per_amp_Nm_A[j] = dp.gear_ratio * dp.torque_constant_Nm_A;
      d.gear_ratio[j] = dp.gear_ratio;
      d.reflected_inertia_kg_m2[j] = dp.gear_ratio * dp.gear_ratio * dp.rotor_inertia_kg_m2;
      d.coulomb_Nm[j] = dp.coulomb_friction_Nm;
      d.viscous_Nm_s[j] = dp.viscous_friction_Nm_s;
    }
    return d;
  }

  // Motor current that produces joint torque tau.
  Vec3 current_for_torque(const Vec3& tau_Nm) const noexcept {
    return tau_Nm.cwiseQuotient(torque_per_amp_Nm_A);
  }
  // Back-EMF at joint speed qd: Ke Kg qd.
  Vec3 back_emf_V(const Vec3& qd_rad_s) const noexcept {
    return back_emf_V_s.cwiseProduct(gear_ratio).cwiseProduct(qd_rad_s);
  }
  // Steady-state voltage for a current at a speed (no L di/dt): R i + Ke Kg qd.
  Vec3 voltage_for(const Vec3& i_A, const Vec3& qd_rad_s) const noexcept {
    return resistance_Ohm.cwiseProduct(i_A) + back_emf_V(qd_rad_s);
  }
};

}  // namespace llrr::firmware
