#include "firmware/control/pid_controller.h"

#include <algorithm>
#include <cmath>

#include "firmware/control/output_stage.h"

namespace llrr::firmware {
namespace {
Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

PidController::PidController(const PidConfig& config, double supply_V) noexcept
    : PidController(config, OutputStage(supply_V)) {}

PidController::PidController(const PidConfig& config, const OutputStage& stage) noexcept
    : config_(config),
      stage_(stage),
      kp_(vec(config.kp_V_rad)),
      ki_(vec(config.ki_V_rad_s)),
      kd_(vec(config.kd_V_s_rad)),
      kv_(vec(config.kv_V_s_rad)),
      ka_(vec(config.ka_V_s2_rad)),
      i_limit_(vec(config.integrator_limit_V)) {}

void PidController::reset(const JointState& state) noexcept {
  integrator_V_.setZero();
  // Start the D filter where the unfiltered term would be for a still reference, so the
  // first output has no filter transient.
  d_filtered_V_ = config_.derivative == PidConfig::Derivative::kOnMeasurement
                      ? Vec3(-kd_.cwiseProduct(state.qd_rad_s))
                      : Vec3(Vec3::Zero());
}

ControlOutput PidController::update(const JointState& state, const Reference& ref_in, double dt_s) noexcept {
  if (!all_finite(state, ref_in, dt_s)) return non_finite_output();
  const Reference ref = stage_.capped(ref_in);

  const Vec3 e = ref.q_rad - state.q_rad;
  const Vec3 d_raw = config_.derivative == PidConfig::Derivative::kOnError
                         ? Vec3(kd_.cwiseProduct(ref.qd_rad_s - state.qd_rad_s))
                         : Vec3(-kd_.cwiseProduct(state.qd_rad_s));
  if (config_.derivative_filter_Hz > 0.0) {
    const double tau = 1.0 / (2.0 * 3.14159265358979323846 * config_.derivative_filter_Hz);
    d_filtered_V_ += (dt_s / (tau + dt_s)) * (d_raw - d_filtered_V_);
  } else {
    d_filtered_V_ = d_raw;
  }

  const Vec3 u = kp_.cwiseProduct(e) + integrator_V_ + d_filtered_V_ + kv_.cwiseProduct(ref.qd_rad_s) +
                 ka_.cwiseProduct(ref.qdd_rad_s2);
  ControlOutput out = stage_.apply(u, state, dt_s);
  if (out.non_finite) return non_finite_output();

  // Integrate after saturating so the back-calculation sees this cycle's excess.
  for (int j = 0; j < 3; ++j) {
    const double excess = out.voltage_V[j] - u[j];
    const double next = integrator_V_[j] + dt_s * (ki_[j] * e[j] + config_.anti_windup_gain_1_s * excess);
    integrator_V_[j] = std::clamp(next, -i_limit_[j], i_limit_[j]);
  }
  return out;
}

}  // namespace llrr::firmware
