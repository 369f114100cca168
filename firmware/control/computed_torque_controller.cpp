#include "firmware/control/computed_torque_controller.h"

#include <algorithm>

#include "firmware/control/friction_compensation.h"
#include "firmware/control/output_stage.h"

namespace llrr::firmware {
namespace {
Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

ComputedTorqueController::ComputedTorqueController(const ComputedTorqueConfig& config, double supply_V,
                                                   const llrr::sim::RobotParams& params, const OutputCaps& caps) noexcept
    : config_(config),
      stage_(supply_V, caps, DriveModel::from(params)),
      model_(params),
      drive_(DriveModel::from(params)),
      kp_(vec(config.kp_1_s2)),
      kd_(vec(config.kd_1_s)),
      ki_(vec(config.ki_1_s3)),
      i_limit_(vec(config.integrator_limit_rad_s2)) {
  current_loop_.configure(vec(config.current_kp_V_A), vec(config.current_ki_V_A_s),
                          vec(config.current_integrator_limit_V));
}

void ComputedTorqueController::reset(const JointState& /*state*/) noexcept {
  integrator_.setZero();
  current_loop_.reset();
  have_prev_ = false;
}

ControlOutput ComputedTorqueController::update(const JointState& state, const Reference& ref_in,
                                               double dt_s) noexcept {
  if (!all_finite(state, ref_in, dt_s)) return non_finite_output();
  const Reference ref = stage_.capped(ref_in);

  llrr::sim::RigidTerms terms;
  model_.compute(state.q_rad, state.qd_rad_s, terms);
  if (config_.rotor_inertia) terms.M.diagonal() += drive_.reflected_inertia_kg_m2;

  const Vec3 e = ref.q_rad - state.q_rad;
  const Vec3 ed = ref.qd_rad_s - state.qd_rad_s;
  const Vec3 qdd_cmd = ref.qdd_rad_s2 + kp_.cwiseProduct(e) + kd_.cwiseProduct(ed) + integrator_;
  const Vec3 friction =
      friction_compensation_Nm(config_.friction_compensation * drive_.coulomb_Nm,
                               config_.friction_compensation * drive_.viscous_Nm_s, config_.coulomb_smoothing_rad_s,
                               ref.qd_rad_s, state.qd_rad_s);
  const Vec3 tau = terms.M * qdd_cmd + terms.C_qd + terms.G + friction;
  const Vec3 i_des = drive_.current_for_torque(tau);

  Vec3 u = drive_.voltage_for(i_des, state.qd_rad_s);
  if (config_.inductance_feedforward && have_prev_ && dt_s > 0.0) {
    u += drive_.inductance_H.cwiseProduct(i_des - i_des_prev_A_) / dt_s;
  }
  if (config_.current_loop) u += current_loop_.correction_V(i_des, state.current_A);

  ControlOutput out = stage_.apply(u, state, dt_s);
  if (out.non_finite) return non_finite_output();

  if (config_.current_loop) current_loop_.integrate(i_des, state.current_A, out, u, dt_s);
  // Conditional integration: freeze a joint's integral while its output is saturated and the
  // error would drive it deeper.
  for (int j = 0; j < 3; ++j) {
    if (ki_[j] == 0.0) continue;
    if (out.saturated[static_cast<std::size_t>(j)] && e[j] * u[j] > 0.0) continue;
    integrator_[j] = std::clamp(integrator_[j] + dt_s * ki_[j] * e[j], -i_limit_[j], i_limit_[j]);
  }
  tau_Nm_ = tau;
  i_des_A_ = i_des;
  i_des_prev_A_ = i_des;
  have_prev_ = true;
  return out;
}

}  // namespace llrr::firmware
