#include "firmware/control/impedance_controller.h"

#include "firmware/control/friction_compensation.h"
#include "firmware/control/output_stage.h"

namespace llrr::firmware {
namespace {
Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

ImpedanceController::ImpedanceController(const ImpedanceConfig& config, double supply_V,
                                         const llrr::sim::RobotParams& params, const OutputCaps& caps) noexcept
    : config_(config),
      stage_(supply_V, caps, DriveModel::from(params)),
      model_(params),
      drive_(DriveModel::from(params)),
      k_(vec(config.stiffness_Nm_rad)),
      d_(vec(config.damping_Nm_s_rad)),
      guidance_(config.guidance_percent, config.guidance_rate_percent_s) {}

void ImpedanceController::reset(const JointState& /*state*/) noexcept { tau_Nm_.setZero(); }

ControlOutput ImpedanceController::update(const JointState& state, const Reference& ref_in, double dt_s) noexcept {
  if (!all_finite(state, ref_in, dt_s)) return non_finite_output();
  const Reference ref = stage_.capped(ref_in);
  const double g = guidance_.step(dt_s) / 100.0;

  Vec3 tau = friction_compensation_Nm(config_.coulomb_compensation * drive_.coulomb_Nm,
                                      config_.viscous_compensation * drive_.viscous_Nm_s,
                                      config_.coulomb_smoothing_rad_s, state.qd_rad_s, state.qd_rad_s);
  if (config_.gravity_compensation) tau += model_.gravity(state.q_rad);
  if (g > 0.0) {
    Vec3 assist = k_.cwiseProduct(ref.q_rad - state.q_rad) + d_.cwiseProduct(ref.qd_rad_s - state.qd_rad_s);
    if (config_.inertia_feedforward) {
      Mat3 M = model_.mass_matrix(state.q_rad);
      if (config_.rotor_inertia) M.diagonal() += drive_.reflected_inertia_kg_m2;
      assist += M * ref.qdd_rad_s2;
    }
    tau += g * assist;
  }

  const Vec3 u = drive_.resistance_Ohm.cwiseProduct(drive_.current_for_torque(tau)) +
                 config_.back_emf_compensation * drive_.back_emf_V(state.qd_rad_s);
  ControlOutput out = stage_.apply(u, state, dt_s);
  if (out.non_finite) return non_finite_output();
  tau_Nm_ = tau;
  return out;
}

}  // namespace llrr::firmware
