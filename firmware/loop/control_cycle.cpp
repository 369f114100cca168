#include "firmware/loop/control_cycle.h"

#include <cmath>
#include <limits>

#include "firmware/safety/command_gate.h"

namespace llrr::firmware {

const char* lifecycle_phase_name(LifecyclePhase p) noexcept {
  switch (p) {
    case LifecyclePhase::kStarting: return "starting";
    case LifecyclePhase::kEnabling: return "enabling";
    case LifecyclePhase::kHolding: return "holding";
    case LifecyclePhase::kRunning: return "running";
    case LifecyclePhase::kStopping: return "stopping";
    case LifecyclePhase::kDisabling: return "disabling";
    case LifecyclePhase::kDone: return "done";
    case LifecyclePhase::kFault: return "fault";
    case LifecyclePhase::kRefused: return "refused";
    case LifecyclePhase::kResting: return "resting";
    case LifecyclePhase::kLowering: return "lowering";
  }
  return "unknown";
}

ControlCycle::ControlCycle(const CyclePlan& plan, JointEstimator& estimator, JointController& controller,
                           Supervisor& supervisor, ReferenceSource* exercise) noexcept
    : plan_(plan), estimator_(estimator), controller_(controller), supervisor_(supervisor), exercise_(exercise) {
  joint_sensor_rad_.fill(std::numeric_limits<double>::quiet_NaN());
  end_.configure(plan_.end);
  joint_sensor_state_.configure(plan_.joint_sensors);
}

void ControlCycle::run_on_joint_sensors(JointState& s) const noexcept {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (supervisor_.failed_channel(j) != PositionChannel::kMotorEncoder || !joint_sensor_state_.valid(j)) continue;
    const auto e = static_cast<Eigen::Index>(j);
    s.q_rad[e] = joint_sensor_state_.q_rad(j);
    s.qd_rad_s[e] = joint_sensor_state_.qd_rad_s(j);
  }
}

void ControlCycle::begin_end(double t_s) noexcept {
  if (!plan_.end.enabled) {
    if (supervisor_.request_disable()) {
      end_off_s_ = t_s;
      phase_ = LifecyclePhase::kDisabling;
      phase_t0_s_ = t_s;
    }
    return;
  }
  // From where the reference rests now: the hold the stop (or the catch) ended in.
  controller_.lead_fully();
  end_.begin(t_s + plan_.period_s, ref_.q_rad);
  phase_ = LifecyclePhase::kResting;
  phase_t0_s_ = t_s;
}

Reference ControlCycle::hold_reference(double t_s) const noexcept {
  if (!caught_) {
    Reference r;
    r.q_rad = hold_q_rad_;
    return r;
  }
  return to_reference(catch_.eval(t_s - catch_t0_s_));
}

void ControlCycle::step(double t_s, hal::TimeNs now_ns, double dt_s, int consecutive_overruns, int overruns_in_window,
                        const hal::Feedback& fb, hal::Command& cmd, TelemetryRecord& rec) noexcept {
  if (first_) {
    estimator_.reset(fb);
    first_ = false;
  }
  const JointState motor_state = estimator_.update(fb, dt_s);
  joint_sensor_state_.update(fb, now_ns);
  state_ = motor_state;
  run_on_joint_sensors(state_);

  // The reference: the measured pose until the drives report enabled (a limb that sags
  // through the enable delay takes the reference along, so nothing jumps when the output
  // passes), then a hold where they came on, then the exercise, whose soft start is planned
  // again from that hold when it begins.
  // The end sequence, once begun, owns the reference and the output's scale to the end (a
  // fault takes over from it: the supervisor's reaction, its hold, at full output).
  const bool ending = end_.stage() != EndSequence::Stage::kIdle && phase_ != LifecyclePhase::kFault;
  if (ending) {
    ref_ = end_.reference(t_s);
  } else if (exercise_ != nullptr && run_t0_s_ >= 0.0) {
    ref_ = exercise_->sample(t_s - run_t0_s_);
  } else {
    if (phase_ == LifecyclePhase::kStarting || phase_ == LifecyclePhase::kEnabling) hold_q_rad_ = state_.q_rad;
    ref_ = hold_reference(t_s);
  }
  if (t_s < plan_.start_window_s) {
    if (have_prev_ref_) {
      for (std::size_t j = 0; j < hal::kJointCount; ++j) {
        const auto e = static_cast<Eigen::Index>(j);
        start_step_rad_[j] = std::fmax(start_step_rad_[j], std::fabs(ref_.q_rad[e] - prev_ref_q_rad_[e]));
      }
    }
    prev_ref_q_rad_ = ref_.q_rad;
    have_prev_ref_ = true;
  }
  if (plan_.joint_sensors.present) {
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      const hal::JointFeedback& f = fb.joints[j];
      if (f.joint_sensor_fresh && f.joint_sensor_ok) {
        joint_sensor_rad_[j] = joint_sensor_angle_rad(plan_.joint_sensors.joints[j], f.joint_sensor_raw);
      }
    }
  }

  // Holding after a fault: the pose the supervisor monitors, at rest, whatever the exercise
  // or its stop would do next.
  if (supervisor_.holding()) {
    ref_.q_rad = supervisor_.hold_pose();
    ref_.qd_rad_s.setZero();
    ref_.qdd_rad_s2.setZero();
  }
  // A joint cut by a joint-scope fault is shown to the controller at its measured angle, at
  // rest, with that as its reference: no error to act on, and no velocity of a measurement in
  // doubt (an encoder jump reads as tens of rad/s) to couple through a model's Coriolis and
  // inertia terms into the torques of the joints that still hold.
  const std::uint8_t cut = supervisor_.cut_joints();
  JointState seen = state_;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if ((cut & (1u << j)) == 0) continue;
    const auto e = static_cast<Eigen::Index>(j);
    seen.qd_rad_s[e] = 0.0;
    ref_.q_rad[e] = state_.q_rad[e];
    ref_.qd_rad_s[e] = 0.0;
    ref_.qdd_rad_s2[e] = 0.0;
  }

  const bool armed = supervisor_.powered();
  // Nothing reaches the drives while disarmed, so keep the controller reset at the measured
  // state: it starts bumpless, with no integral wound up while the limb was loose.
  if (!armed) controller_.reset(seen);
  ControlOutput out = controller_.update(seen, ref_, dt_s);
  // Lowering: the holding torque goes to zero along a ramp while the bridges stay on; zero
  // duty shorts the windings, the braking a disabled drive gives, so the leg settles onto
  // what carries it before anything is switched off.
  if (ending) out.voltage_V *= end_.output_scale(t_s);

  SupervisorInput in;
  in.now_ns = now_ns;
  in.feedback = &fb;
  in.state = motor_state;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    in.joint_sensor_q_rad[e] = joint_sensor_state_.q_rad(j);
    in.joint_sensor_qd_rad_s[e] = joint_sensor_state_.qd_rad_s(j);
  }
  in.reference = ref_;
  in.output = out;
  in.guidance = controller_.guidance_fraction();
  in.consecutive_overruns = consecutive_overruns;
  in.overruns_in_window = overruns_in_window;
  in.stop_finished = exercise_ != nullptr ? (run_t0_s_ < 0.0 || exercise_->finished(t_s - run_t0_s_)) : true;
  const SupervisorVerdict v = supervisor_.update(in);
  // A joint moved onto its joint sensor by this verdict stops from that sensor's state.
  run_on_joint_sensors(state_);
  if (v.begin_controlled_stop && exercise_ != nullptr && run_t0_s_ >= 0.0) {
    if (v.stop_from_measured) {
      exercise_->request_stop_from(t_s - run_t0_s_, state_.q_rad, state_.qd_rad_s);
    } else {
      exercise_->request_stop(t_s - run_t0_s_);
    }
  }

  cmd = make_command(v, out, plan_.supply_V);
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    cmd.joints[j].duty *= static_cast<float>(plan_.direction[j]);
  }

  // The exercise's tracking: RUNNING, and the stop that ends it (not a stop before it ran).
  if ((v.state == SafetyState::kRunning || v.state == SafetyState::kStopping) && run_t0_s_ >= 0.0) {
    ++tracking_.samples;
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      const auto e = static_cast<Eigen::Index>(j);
      const double err = ref_.q_rad[e] - state_.q_rad[e];
      tracking_.sum_sq_error_rad2[j] += err * err;
      tracking_.max_abs_error_rad[j] = std::fmax(tracking_.max_abs_error_rad[j], std::fabs(err));
    }
  }
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    tracking_.peak_abs_current_A[j] = std::fmax(tracking_.peak_abs_current_A[j], std::fabs(state_.current_A[e]));
    tracking_.max_abs_q_rad[j] = std::fmax(tracking_.max_abs_q_rad[j], std::fabs(state_.q_rad[e]));
  }

  advance_lifecycle(t_s, v, fb);

  rec.t_s = t_s;
  rec.state = static_cast<std::uint8_t>(v.state);
  rec.fault_bits = supervisor_.fault_bits();
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    rec.q_ref_rad[j] = ref_.q_rad[e];
    rec.qd_ref_rad_s[j] = ref_.qd_rad_s[e];
    rec.q_rad[j] = state_.q_rad[e];
    rec.qd_rad_s[j] = state_.qd_rad_s[e];
    rec.current_A[j] = fb.joints[j].current_A;
    rec.duty[j] = cmd.joints[j].duty;
    rec.voltage_V[j] = static_cast<double>(cmd.joints[j].duty) * plan_.direction[j] * plan_.supply_V;
    rec.drive_status[j] = fb.joints[j].status;
    rec.drive_faults[j] = fb.joints[j].faults;
    rec.q_joint_rad[j] = joint_sensor_rad_[j];
  }
}

void ControlCycle::advance_lifecycle(double t_s, const SupervisorVerdict& v, const hal::Feedback& fb) noexcept {
  auto enter = [this, t_s](LifecyclePhase p) {
    phase_ = p;
    phase_t0_s_ = t_s;
  };
  last_t_s_ = t_s;
  if (v.state == SafetyState::kFault && phase_ == LifecyclePhase::kStarting) {
    // A fault before anything was enabled (a drive fault or an over-current reading at
    // power-up, the e-stop...): recorded by the supervisor, and the start is refused for it.
    start_refusal_ = supervisor_.enable_block();
    enter(LifecyclePhase::kRefused);
    failure_ = "drive enable refused: a fault at power-up";
    return;
  }
  if (v.state == SafetyState::kFault && phase_ != LifecyclePhase::kFault) {
    enter(LifecyclePhase::kFault);
    failure_ = "fault";
  }
  const bool live = phase_ != LifecyclePhase::kDone && phase_ != LifecyclePhase::kFault &&
                    phase_ != LifecyclePhase::kRefused;
  if (operator_power_off_ && !operator_power_off_taken_ && live) {
    operator_power_off_taken_ = operator_stop_taken_ = true;
    supervisor_.request_power_off();
    if (phase_ == LifecyclePhase::kStarting) {
      enter(LifecyclePhase::kDone);
    } else if (phase_ != LifecyclePhase::kDisabling) {
      enter(LifecyclePhase::kDisabling);
    }
    return;
  }
  if (operator_stop_ && live) operator_stop_taken_ = true;
  // An operator's stop ends the session as its duration does.
  const bool duration_over = (plan_.duration_s > 0.0 && t_s >= plan_.duration_s) || operator_stop_;
  switch (phase_) {
    case LifecyclePhase::kStarting:
      if (operator_stop_) {
        enter(LifecyclePhase::kDone);  // nothing was enabled
        break;
      }
      // One cycle of disabled observation first: the supervisor refuses to enable a limb it
      // has not seen inside its soft limits.
      if (supervisor_.request_enable()) {
        enter(LifecyclePhase::kEnabling);
      } else if (t_s - phase_t0_s_ >= plan_.start_timeout_s) {
        start_refusal_ = supervisor_.enable_block();
        enter(LifecyclePhase::kRefused);
        failure_ = "drive enable refused by the supervisor";
      }
      break;
    case LifecyclePhase::kEnabling:
      if (operator_stop_) {
        if (supervisor_.request_disable()) enter(LifecyclePhase::kDisabling);
      } else if (v.state == SafetyState::kEnabled) {
        // The limb may still be moving (sagging through the enable delay): the hold begins
        // at the measured pose and speed and brings it to rest smoothly, no step in either.
        Sample3 measured;
        measured.pos = state_.q_rad;
        measured.vel = state_.qd_rad_s;
        catch_ = SoftStop::from_state(measured, SoftStopSettings{plan_.catch_deceleration_rad_s2, plan_.settle_s});
        catch_t0_s_ = t_s;
        caught_ = true;
        hold_q_rad_ = catch_.end_pos();
        enter(LifecyclePhase::kHolding);
      }
      break;
    case LifecyclePhase::kHolding:
      if (duration_over || (exercise_ == nullptr && plan_.duration_s <= 0.0)) {
        // Not before the catch has brought the limb to rest: the end starts from a hold.
        if (t_s - catch_t0_s_ >= catch_.duration_s()) begin_end(t_s);
      } else if (exercise_ != nullptr && t_s - phase_t0_s_ >= plan_.settle_s &&
                 t_s - catch_t0_s_ >= catch_.duration_s()) {
        if (supervisor_.request_run()) {
          run_t0_s_ = t_s + plan_.period_s;  // the exercise's t = 0 is the next cycle
          exercise_->restart_from(hold_q_rad_);
          enter(LifecyclePhase::kRunning);
        }
      }
      break;
    case LifecyclePhase::kRunning:
      if (v.state == SafetyState::kEnabled) {
        // The supervisor ended the run on its own (a stop it completed): end from that hold.
        begin_end(t_s);
      } else if (v.state == SafetyState::kStopping) {
        enter(LifecyclePhase::kStopping);
      } else if (duration_over || exercise_->finished(t_s + plan_.period_s - run_t0_s_)) {
        if (supervisor_.request_stop()) enter(LifecyclePhase::kStopping);
      }
      break;
    case LifecyclePhase::kStopping:
      if (v.state == SafetyState::kEnabled) {
        begin_end(t_s);
      } else if (v.state == SafetyState::kDisabled) {
        if (supervisor_.request_disable()) enter(LifecyclePhase::kDisabling);
      }
      break;
    case LifecyclePhase::kResting:
    case LifecyclePhase::kLowering:
      if (end_.update(t_s, state_.qd_rad_s)) {
        if (supervisor_.request_disable()) {
          end_off_s_ = t_s;
          enter(LifecyclePhase::kDisabling);
        }
      } else if (end_.stage() == EndSequence::Stage::kLowering && phase_ != LifecyclePhase::kLowering) {
        enter(LifecyclePhase::kLowering);
      }
      break;
    case LifecyclePhase::kDisabling: {
      bool any_enabled = false;
      for (const auto& j : fb.joints) any_enabled = any_enabled || (j.status & hal::status::kEnabled) != 0;
      if (v.state == SafetyState::kDisabled && !any_enabled) {
        enter(LifecyclePhase::kDone);
      } else if (t_s - phase_t0_s_ > plan_.disable_timeout_s) {
        enter(LifecyclePhase::kRefused);
        failure_ = "drives did not report disabled within the disable timeout";
      }
      break;
    }
    case LifecyclePhase::kFault:
      if (t_s - phase_t0_s_ >= plan_.epilogue_s) {
        // Joints still holding after the observation are powered off, and the session ends
        // with the cycle that sends their enable bits low.
        if (supervisor_.holding()) {
          supervisor_.request_power_off();
        } else {
          fault_epilogue_over_ = true;
        }
      }
      break;
    case LifecyclePhase::kDone:
    case LifecyclePhase::kRefused:
      break;
  }
}

}  // namespace llrr::firmware
