#include "firmware/referencing/homing.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {
namespace {

// A joint counts as stopped below this fraction of its approach speed.
constexpr double kStoppedFraction = 0.25;
// The stage's reference has arrived when the joint is this close to it.
constexpr double kArrivedRad = 0.5 * 0.017453292519943295;
// The loop's bandwidth is capped here so the velocity observer's lag (50 Hz on the shipped
// boards) keeps its phase margin on a light joint.
constexpr double kMaxBandwidthRad_s = 2.0 * 3.14159265358979323846 * 8.0;

}  // namespace

const char* homing_failure_name(HomingFailure f) noexcept {
  switch (f) {
    case HomingFailure::kNone: return "none";
    case HomingFailure::kTravelLimit: return "homing-travel-limit";
    case HomingFailure::kTimeout: return "homing-timeout";
    case HomingFailure::kBlocked: return "homing-blocked";
    case HomingFailure::kOvercurrent: return "homing-overcurrent";
    case HomingFailure::kOverspeed: return "homing-overspeed";
    case HomingFailure::kDriveFault: return "homing-drive-fault";
    case HomingFailure::kEnableTimeout: return "homing-enable-timeout";
    case HomingFailure::kStaleFeedback: return "homing-stale-feedback";
    case HomingFailure::kEstop: return "homing-estop";
    case HomingFailure::kOverruns: return "homing-overruns";
    case HomingFailure::kNonFinite: return "homing-non-finite";
    case HomingFailure::kOperatorStop: return "homing-stopped";
  }
  return "unknown";
}

HomingCycle::HomingCycle(const HomingPlan& plan) noexcept : plan_(plan), estimator_(plan.estimator) {
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const HomingJointConfig& c = plan_.joints[k];
    cap_Nm_[j] = c.current_cap_A * plan_.torque_per_amp_Nm_A[j];
    // Stiff enough that a lead of kHomingLeadRad alone asks for the cap (so that is all the
    // reference can wind into a stop), critically damped for the largest inertia the joint
    // carries (over-damped for any smaller), and an integral at a fifth of the loop's
    // bandwidth for the load (gravity, friction) the law does not model.
    const double J = std::max(plan_.inertia_kg_m2[j], 1e-6);
    double kp = cap_Nm_[j] / kHomingLeadRad;
    kp = std::min(kp, J * kMaxBandwidthRad_s * kMaxBandwidthRad_s);
    const double w = std::sqrt(kp / J);
    kp_[j] = kp;
    kd_[j] = 2.0 * std::sqrt(kp * J);
    ki_[j] = kp * w / 5.0;
    zero_[k] = plan_.estimator.zero_offset_counts[k];
  }
}

void HomingCycle::fail(HomingFailure f, int joint, double value, hal::TimeNs now_ns) noexcept {
  if (phase_ == Phase::kFailed) return;
  phase_ = Phase::kFailed;
  failure_ = f;
  failure_joint_ = joint;
  failure_value_ = value;
  failure_ns_ = now_ns;
}

bool HomingCycle::protections(hal::TimeNs now_ns, int consecutive_overruns, const hal::Feedback& fb) noexcept {
  if (fb.estop_pressed) {
    fail(HomingFailure::kEstop, -1, 1.0, now_ns);
    return false;
  }
  if (consecutive_overruns >= plan_.max_consecutive_overruns) {
    fail(HomingFailure::kOverruns, -1, consecutive_overruns, now_ns);
    return false;
  }
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const hal::JointFeedback& f = fb.joints[k];
    const double q = state_.q_rad[j], qd = state_.qd_rad_s[j], i = state_.current_A[j];
    if (!std::isfinite(q) || !std::isfinite(qd) || !std::isfinite(i)) {
      fail(HomingFailure::kNonFinite, j, 0.0, now_ns);
      return false;
    }
    if (f.faults != 0 || (f.status & hal::status::kFault) != 0) {
      fail(HomingFailure::kDriveFault, j, f.faults, now_ns);
      return false;
    }
    if (phase_ == Phase::kHoming && (f.status & hal::status::kEnabled) == 0) {
      fail(HomingFailure::kDriveFault, j, f.status, now_ns);
      return false;
    }
    if (now_ns - last_fresh_ns_[k] > plan_.stale_timeout_ns) {
      fail(HomingFailure::kStaleFeedback, j, 1e-9 * static_cast<double>(now_ns - last_fresh_ns_[k]), now_ns);
      return false;
    }
    if (std::fabs(i) > plan_.current_limit_A[k]) {
      fail(HomingFailure::kOvercurrent, j, i, now_ns);
      return false;
    }
    if (std::fabs(qd) > plan_.joints[k].velocity_max_rad_s) {
      fail(HomingFailure::kOverspeed, j, qd, now_ns);
      return false;
    }
    if (phase_ == Phase::kHoming && std::fabs(q - q_start_[j]) > plan_.joints[k].travel_max_rad) {
      fail(HomingFailure::kTravelLimit, j, q - q_start_[j], now_ns);
      return false;
    }
  }
  return true;
}

void HomingCycle::start_joint(hal::TimeNs now_ns) noexcept {
  const std::size_t k = plan_.order[step_];
  const auto j = static_cast<int>(k);
  const HomingJointConfig& c = plan_.joints[k];
  const double s = c.at_max ? 1.0 : -1.0;
  stage_ = Stage::kClear;
  joint_t0_ns_ = stage_t0_ns_ = now_ns;
  contact_since_ns_ = -1;
  q_ref_[j] = state_.q_rad[j];
  target_rad_ = state_.q_rad[j] - s * kHomingClearRad;
}

void HomingCycle::advance_joint(hal::TimeNs now_ns, double dt_s) noexcept {
  const std::size_t k = plan_.order[step_];
  const auto j = static_cast<int>(k);
  const HomingJointConfig& c = plan_.joints[k];
  const double s = c.at_max ? 1.0 : -1.0;
  const double q = state_.q_rad[j], qd = state_.qd_rad_s[j], i = state_.current_A[j];
  if (now_ns - joint_t0_ns_ > static_cast<hal::TimeNs>(c.timeout_s * 1e9)) {
    fail(HomingFailure::kTimeout, j, 1e-9 * static_cast<double>(now_ns - joint_t0_ns_), now_ns);
    return;
  }
  const bool stopped = std::fabs(qd) <= kStoppedFraction * c.approach_rad_s;
  // Pushing in direction d at the threshold with the joint stopped, for hold_s: resistance.
  auto resisted = [&](double d) noexcept {
    if (!(d * i >= c.current_threshold_A && stopped)) {
      contact_since_ns_ = -1;
      return false;
    }
    if (contact_since_ns_ < 0) contact_since_ns_ = now_ns;
    return static_cast<double>(now_ns - contact_since_ns_) * 1e-9 >= c.hold_s;
  };
  // Moves the reference at the approach speed in direction d, never more than the lead ahead
  // of the joint (a joint held back does not wind it up); true once it has reached `target`.
  auto move = [&](double d, bool has_target) noexcept {
    q_ref_[j] += d * c.approach_rad_s * dt_s;
    qd_ref_[j] = d * c.approach_rad_s;
    if (d * (q_ref_[j] - q) > kHomingLeadRad) q_ref_[j] = q + d * kHomingLeadRad;
    if (has_target && d * (q_ref_[j] - target_rad_) >= 0.0) {
      q_ref_[j] = target_rad_;
      qd_ref_[j] = 0.0;
      return true;
    }
    return false;
  };

  switch (stage_) {
    case Stage::kClear:
      if (resisted(-s)) {
        fail(HomingFailure::kBlocked, j, q - q_start_[j], now_ns);
        return;
      }
      if (move(-s, true) && std::fabs(q - target_rad_) <= kArrivedRad) {
        stage_ = Stage::kApproach;
        stage_t0_ns_ = now_ns;
        contact_since_ns_ = -1;
        approach_start_rad_ = q;
        free_integral_Nm_[j] = integral_Nm_[j];
      }
      break;
    case Stage::kApproach: {
      if (contact_since_ns_ < 0 && std::fabs(qd) >= 0.5 * c.approach_rad_s) free_integral_Nm_[j] = integral_Nm_[j];
      const bool contact = resisted(s);
      if (!contact) {
        move(s, false);
        break;
      }
      // Resistance before the joint is back where it started the approach: not the stop.
      if (s * (q - approach_start_rad_) < 0.5 * kHomingClearRad) {
        fail(HomingFailure::kBlocked, j, q - q_start_[j], now_ns);
        return;
      }
      // The motor-derived angle here is the stop's: zero = counts - stop / rad_per_count.
      const auto from_zero = static_cast<std::int64_t>(std::llround(c.stop_rad / estimator_.rad_per_count(k)));
      zero_[k] = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts_[k]) -
                                           static_cast<std::uint32_t>(static_cast<std::uint64_t>(from_zero)));
      contact_ns_[k] = now_ns;
      contact_current_A_[k] = i;
      contact_rad_ = q;
      target_rad_ = q - s * c.backoff_rad;
      q_ref_[j] = q;
      qd_ref_[j] = 0.0;
      // Leave the stop carrying the load of free motion, not the push into the stop.
      integral_Nm_[j] = free_integral_Nm_[j];
      stage_ = Stage::kBackoff;
      stage_t0_ns_ = now_ns;
      break;
    }
    case Stage::kBackoff:
      if (move(-s, true)) {
        stage_ = Stage::kSettle;
        stage_t0_ns_ = now_ns;
      }
      break;
    case Stage::kSettle:
      qd_ref_[j] = 0.0;
      if (static_cast<double>(now_ns - stage_t0_ns_) * 1e-9 >= kHomingSettleS) {
        ++step_;
        if (step_ >= plan_.order.size()) {
          phase_ = Phase::kDisabling;
        } else {
          start_joint(now_ns);
        }
      }
      break;
  }
}

void HomingCycle::control(double dt_s, hal::Command& cmd) noexcept {
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double e = q_ref_[j] - state_.q_rad[j];
    const double tau = kp_[j] * e + kd_[j] * (qd_ref_[j] - state_.qd_rad_s[j]) + integral_Nm_[j];
    const double sat = std::clamp(tau, -cap_Nm_[j], cap_Nm_[j]);
    // Conditional integration: frozen while the cap holds the output.
    if (sat == tau) integral_Nm_[j] = std::clamp(integral_Nm_[j] + ki_[j] * e * dt_s, -cap_Nm_[j], cap_Nm_[j]);
    const double i_des = sat / plan_.torque_per_amp_Nm_A[j];
    const double u = std::clamp(plan_.resistance_Ohm[j] * i_des + plan_.back_emf_V_s_rad[j] * state_.qd_rad_s[j],
                                -plan_.supply_V, plan_.supply_V);
    cmd.joints[k].duty = static_cast<float>(static_cast<double>(plan_.direction[k]) * u / plan_.supply_V);
    cmd.joints[k].enable = true;
  }
}

void HomingCycle::step(hal::TimeNs now_ns, double dt_s, int consecutive_overruns, const hal::Feedback& fb,
                       hal::Command& cmd) noexcept {
  cmd = hal::Command{};
  if (done()) return;
  if (first_) {
    first_ = false;
    estimator_.reset(fb);
    phase_t0_ns_ = now_ns;
    last_fresh_ns_.fill(now_ns);
    enabled_once_ = true;  // the enable is asked for from this cycle on
  }
  state_ = estimator_.update(fb, dt_s);
  for (std::size_t k = 0; k < 3; ++k) {
    counts_[k] = fb.joints[k].encoder_counts;
    if (fb.joints[k].fresh) last_fresh_ns_[k] = now_ns;
  }
  if (phase_ == Phase::kDisabling) {
    phase_ = Phase::kDone;  // releasing enable disables the bridges at once
    return;
  }
  if (stop_requested_) {
    fail(HomingFailure::kOperatorStop, -1, 0.0, now_ns);
    return;
  }
  if (!protections(now_ns, consecutive_overruns, fb)) return;
  if (phase_ == Phase::kEnabling) {
    // Until every drive is on, the reference is the measured pose (a limb sagging through
    // the enable delay takes it along); from then on a hold there.
    q_ref_ = state_.q_rad;
    qd_ref_.setZero();
    integral_Nm_.setZero();
    bool all = true;
    int first_off = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      const bool on = (fb.joints[k].status & hal::status::kEnabled) != 0;
      if (!on && first_off < 0) first_off = static_cast<int>(k);
      all = all && on;
    }
    if (all) {
      phase_ = Phase::kHoming;
      q_start_ = state_.q_rad;
      step_ = 0;
      start_joint(now_ns);
    } else if (now_ns - phase_t0_ns_ > plan_.enable_timeout_ns) {
      fail(HomingFailure::kEnableTimeout, first_off, fb.joints[static_cast<std::size_t>(first_off)].status, now_ns);
      return;
    }
  } else if (phase_ == Phase::kHoming) {
    advance_joint(now_ns, dt_s);
    if (phase_ == Phase::kFailed) return;
  }
  if (phase_ == Phase::kDisabling) return;  // the command stays all-off
  control(dt_s, cmd);
}

}  // namespace llrr::firmware
