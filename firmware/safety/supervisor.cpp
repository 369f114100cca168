#include "firmware/safety/supervisor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace llrr::firmware {

namespace {

using FC = FaultCode;

constexpr std::uint32_t bits_of(std::initializer_list<FC> codes) noexcept {
  std::uint32_t b = 0;
  for (FC c : codes) b |= fault_bit(c);
  return b;
}

// Which checks may raise a fault in which state. Always: the operator and the execution
// itself. Powered (drives enabled or being enabled): anything that makes the motion unsafe
// or the measurement untrustworthy. Armed (enable sequence complete): checks that need the
// drives to be following, or a meaningful reference.
constexpr std::uint32_t kAlways = bits_of({FC::kEstop, FC::kNonFiniteOutput, FC::kOverruns, FC::kDriveNotDisabled});
constexpr std::uint32_t kPowered =
    bits_of({FC::kStaleFeedback, FC::kOvercurrent, FC::kEncoderJump, FC::kHardLimit,
             FC::kHardLimitPredicted, FC::kOverspeed, FC::kBusError, FC::kBusOff, FC::kNoDriveOnBus,
             FC::kJointSensorMismatch, FC::kJointSensorLost, FC::kWindingTemperature});
constexpr std::uint32_t kArmed = bits_of({FC::kDriveFault, FC::kVelocityLimit, FC::kSoftLimit,
                                          FC::kEncoderFrozen, FC::kTrackingError, FC::kHoldMotion,
                                          FC::kHoldOverpowered});
// Raisable while DISABLED too: a drive that reports a fault, or a current reading beyond
// the limit, before it is enabled is a fault on record, not just a refused enable (the
// enable's rising edge would clear the drive's sticky fault bits unrecorded).
// So is a joint sensor that disagrees with its motor encoder or is lost once referenced:
// the angle the enable would start from is in doubt.
// A bus that is off or empty is on record before an enable could try it.
constexpr std::uint32_t kAtRest = bits_of({FC::kDriveFault, FC::kOvercurrent, FC::kJointSensorMismatch,
                                           FC::kJointSensorLost, FC::kBusOff, FC::kNoDriveOnBus});
// Conditions that refuse reset() while present. Not the drive fault bits: the drives keep
// them until disabled and re-enabled, so they are checked again by the enable sequence.
constexpr std::uint32_t kResetBlocking =
    bits_of({FC::kEstop, FC::kNonFiniteOutput, FC::kOverruns, FC::kStaleFeedback,
             FC::kOvercurrent, FC::kHardLimit, FC::kOverspeed, FC::kVelocityLimit,
             FC::kJointSensorMismatch, FC::kJointSensorLost, FC::kWindingTemperature, FC::kBusOff,
             FC::kNoDriveOnBus, FC::kDriveNotDisabled});

// When several faults appear in one cycle, the root cause is recorded first: an encoder
// jump also makes the estimated position breach a limit, not the other way round.
constexpr FC kRaiseOrder[] = {
    FC::kEstop,        FC::kNonFiniteOutput, FC::kOverruns,  FC::kBusOff, FC::kNoDriveOnBus,
    FC::kBusError,     FC::kDriveNotDisabled, FC::kDriveFault,      FC::kStaleFeedback,   FC::kEncoderJump, FC::kEncoderFrozen,
    FC::kJointSensorLost, FC::kJointSensorMismatch,
    FC::kOvercurrent,  FC::kWindingTemperature, FC::kHardLimit,       FC::kHardLimitPredicted, FC::kOverspeed,
    FC::kHoldMotion,   FC::kHoldOverpowered, FC::kVelocityLimit, FC::kSoftLimit,      FC::kTrackingError,
};

// The checks of one position channel: once a joint runs on the other, the failed one's
// conditions still block reset and enable, but they raise no further faults.
constexpr std::uint32_t channel_checks(PositionChannel c) noexcept {
  return c == PositionChannel::kMotorEncoder ? bits_of({FC::kEncoderJump, FC::kEncoderFrozen, FC::kJointSensorMismatch})
         : c == PositionChannel::kJointSensor ? bits_of({FC::kJointSensorMismatch, FC::kJointSensorLost})
                                              : 0u;
}

// The checks of a joint's motion against its limits (not of its sensors or drive).
constexpr bool is_motion_code(FC c) noexcept {
  return c == FC::kSoftLimit || c == FC::kHardLimit || c == FC::kVelocityLimit || c == FC::kOverspeed ||
         c == FC::kHoldOverpowered;
}

constexpr std::uint8_t kAllJointsMask = (1u << hal::kJointCount) - 1u;
constexpr std::uint8_t joint_mask(std::size_t j) noexcept { return static_cast<std::uint8_t>(1u << j); }

std::size_t bit_index(FC code) noexcept {
  return static_cast<std::size_t>(std::countr_zero(fault_bit(code)));
}

bool is_channel_code(FC c) noexcept {
  return c == FC::kEncoderJump || c == FC::kJointSensorMismatch || c == FC::kJointSensorLost;
}

bool positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }

hal::TimeNs seconds_to_ns(double s) noexcept {
  return static_cast<hal::TimeNs>(std::llround(s * 1e9));
}

}  // namespace

double tracking_limit_rad(const JointSafetyLimits& l, double guidance) noexcept {
  const double g = std::isfinite(guidance) ? std::clamp(guidance, 0.0, 1.0) : 1.0;
  return l.tracking_error_max_rad + (1.0 - g) * std::fmax(l.tracking_corridor_rad - l.tracking_error_max_rad, 0.0);
}

const char* safety_state_name(SafetyState s) noexcept {
  switch (s) {
    case SafetyState::kDisabled: return "disabled";
    case SafetyState::kEnabled: return "enabled";
    case SafetyState::kRunning: return "running";
    case SafetyState::kStopping: return "stopping";
    case SafetyState::kFault: return "fault";
  }
  return "unknown";
}

bool Supervisor::configure(const SafetyLimits& limits, const JointGeometry& geometry) noexcept {
  const bool idle = (state_ == SafetyState::kDisabled &&
                     drives_.phase() != DriveEnableSequencer::Phase::kEnabling) ||
                    (state_ == SafetyState::kFault && !fault_hold_);
  if (!idle) return false;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const JointSafetyLimits& l = limits.joints[j];
    const bool ordered = std::isfinite(l.hard_min_rad) && std::isfinite(l.hard_max_rad) &&
                         l.hard_min_rad < l.soft_min_rad && l.soft_min_rad < l.soft_max_rad &&
                         l.soft_max_rad < l.hard_max_rad;
    if (!ordered || !positive(l.velocity_max_rad_s) || !positive(l.current_max_A) ||
        !positive(l.tracking_error_max_rad) || !positive(l.encoder_jump_max_rad) ||
        !(std::isfinite(l.tracking_corridor_rad) && l.tracking_corridor_rad >= 0.0) ||
        !(std::isfinite(l.brake_time_s) && l.brake_time_s >= 0.0) ||
        !positive(geometry.counts_per_joint_rad[j])) {
      return false;
    }
    const JointSensorJoint& js = geometry.joint_sensors.joints[j];
    if (geometry.joint_sensors.present &&
        (js.bits < 1 || js.bits > 16 || !positive(js.tolerance_rad) || !std::isfinite(js.window_centre_rad))) {
      return false;
    }
  }
  if (limits.max_consecutive_overruns < 1 || limits.max_overruns_in_window < 1 ||
      limits.overrun_window_cycles < limits.max_overruns_in_window || limits.overrun_window_cycles > 4096 ||
      limits.frozen_encoder_cycles < 1 ||
      !(std::isfinite(limits.frozen_min_motion_rad) && limits.frozen_min_motion_rad >= 0.0) ||
      !(std::isfinite(limits.frozen_min_ref_speed_rad_s) &&
        limits.frozen_min_ref_speed_rad_s >= 0.0) ||
      limits.stale_timeout_ns <= 0 || limits.enable_timeout_ns <= 0 ||
      !positive(limits.stop_time_s) || !positive(limits.standstill_window_rad) ||
      !(std::isfinite(limits.overspeed_factor) && limits.overspeed_factor >= 1.0) ||
      !(std::isfinite(limits.advisory_fraction) && limits.advisory_fraction > 0.0 &&
        limits.advisory_fraction <= 1.0) ||
      !(std::isfinite(limits.soft_limit_approach_rad) && limits.soft_limit_approach_rad >= 0.0) ||
      !positive(limits.winding.thermal_resistance_K_W) || !positive(limits.winding.time_constant_s) ||
      !std::isfinite(limits.winding.ambient_C) || !(limits.winding.trip_C() > limits.winding.ambient_C) ||
      !std::isfinite(limits.winding.copper_alpha_per_K) || !std::isfinite(limits.winding.resistance_ref_C)) {
    return false;
  }
  limits_ = limits;
  geometry_ = geometry;
  const FrozenEncoderDetector::Settings fs{limits.frozen_encoder_cycles,
                                           limits.frozen_min_ref_speed_rad_s,
                                           limits.frozen_min_motion_rad};
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    frozen_[j].configure(fs, geometry.motors[j]);
    joint_sensor_[j].configure(geometry.joint_sensors.joints[j], geometry.joint_sensors.lost_timeout_ns);
    winding_[j].configure(limits.winding, geometry.motors[j].resistance_Ohm);
  }
  coast_ = CoastPredictor{};
  if (geometry.coast_model) coast_.configure(*geometry.coast_model, geometry.disabled_bridge_brakes);
  drives_.set_timeout(limits.enable_timeout_ns);
  configured_ = true;
  return true;
}

EnableBlock Supervisor::enable_block() const noexcept {
  EnableBlock b;
  if (!configured_) {
    b.why = EnableRefusal::kNotConfigured;
  } else if (latched_) {
    b.why = EnableRefusal::kLatched;
    b.code = first_fault_.code;
    b.joint = first_fault_.joint;
    b.value = first_fault_.value;
  } else if (state_ != SafetyState::kDisabled || drives_.phase() == DriveEnableSequencer::Phase::kEnabling) {
    b.why = EnableRefusal::kBusy;
  }
  if (b.why != EnableRefusal::kNone) return b;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (!have_sample_[j]) {
      b.why = EnableRefusal::kNoFeedback;
      b.joint = static_cast<std::int8_t>(j);
      return b;
    }
  }
  for (FC code : kRaiseOrder) {
    const std::uint32_t bit = fault_bit(code);
    if ((bit & kResetBlocking) == 0) continue;
    for (std::size_t k = 0; k < kSlots; ++k) {
      const std::size_t slot = (k + kRobotSlot) % kSlots;  // robot, hip, knee, ankle
      if ((present_[slot] & bit) == 0) continue;
      b.why = EnableRefusal::kCondition;
      b.code = code;
      b.joint = slot == kRobotSlot ? std::int8_t{-1} : static_cast<std::int8_t>(slot);
      b.value = present_value_[slot][bit_index(code)];
      return b;
    }
  }
  if (!last_within_soft_) {
    b.why = EnableRefusal::kOutsideSoftLimits;
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      if ((present_[j] & fault_bit(FC::kSoftLimit)) == 0) continue;
      b.joint = static_cast<std::int8_t>(j);
      b.value = present_value_[j][bit_index(FC::kSoftLimit)];
      break;
    }
  }
  return b;
}

bool Supervisor::request_enable() noexcept {
  if (enable_block().why != EnableRefusal::kNone) {
    ++counters_.refused_requests;
    return false;
  }
  drives_.request_enable();
  return true;
}

bool Supervisor::request_run() noexcept {
  if (state_ != SafetyState::kEnabled || latched_) {
    ++counters_.refused_requests;
    return false;
  }
  state_ = SafetyState::kRunning;
  return true;
}

bool Supervisor::request_stop() noexcept {
  if (state_ == SafetyState::kStopping) return true;
  if (state_ != SafetyState::kRunning) {
    ++counters_.refused_requests;
    return false;
  }
  state_ = SafetyState::kStopping;
  stop_pending_ = true;
  return true;
}

bool Supervisor::request_disable() noexcept {
  switch (state_) {
    case SafetyState::kDisabled:
      drives_.request_disable();  // also abandons an enable sequence in progress
      return true;
    case SafetyState::kFault:
      return true;  // already disabled
    case SafetyState::kEnabled:
      enter_disabled();
      return true;
    case SafetyState::kRunning:
      // Never drop a moving limb: stop along the soft-stop reference first.
      state_ = SafetyState::kStopping;
      stop_pending_ = true;
      disable_after_stop_ = true;
      return true;
    case SafetyState::kStopping:
      disable_after_stop_ = true;
      return true;
  }
  return false;
}

bool fault_blocks_reset(FaultCode code) noexcept { return (fault_bit(code) & kResetBlocking) != 0; }

bool Supervisor::reset() noexcept {
  bool blocked = false;
  for (std::size_t s = 0; s < kSlots; ++s) blocked = blocked || (present_[s] & kResetBlocking) != 0;
  if (state_ != SafetyState::kFault || blocked) {
    ++counters_.refused_requests;
    return false;
  }
  if (fault_hold_) drives_.request_disable();  // the reset ends the holds: every drive off
  state_ = SafetyState::kDisabled;
  latched_ = false;
  fault_hold_ = false;
  cut_ = 0;
  cut_after_stop_ = 0;
  first_fault_ = FaultRecord{};
  fault_bits_ = 0;
  // Drive fault bits still shown are acknowledged by the reset: the drives keep them until
  // the next enable's rising edge clears them, so they are not raised again meanwhile.
  for (std::size_t s = 0; s < kSlots; ++s) recorded_[s] &= fault_bit(FC::kDriveFault);
  for (auto& f : frozen_) f.reset();
  failed_ = {};
  ++counters_.resets;
  return true;
}

void Supervisor::enter_fault() noexcept {
  state_ = SafetyState::kFault;
  latched_ = true;
  stop_pending_ = false;
  disable_after_stop_ = false;
  fault_hold_ = false;
  cut_after_stop_ = 0;
  drives_.request_disable();
}

void Supervisor::enter_fault_holding(const SupervisorInput& in) noexcept {
  state_ = SafetyState::kFault;
  latched_ = true;
  stop_pending_ = false;
  disable_after_stop_ = false;
  fault_hold_ = true;
  cut_after_stop_ = 0;
  // The hold target is the reference where the stop left it (the loop holds it still from
  // here on). A joint still short of it (tracking lag) converging onto it is the hold at
  // work, not motion: each joint's window is widened by its distance from the target now.
  hold_q_ = in.reference.q_rad;
  for (Eigen::Index j = 0; j < 3; ++j) hold_offset_rad_[j] = std::fabs(checked_q_[j] - hold_q_[j]);
  hold_torque_Nm_ = in.state.torque_Nm;
}

bool Supervisor::request_power_off() noexcept {
  if (state_ == SafetyState::kFault) {
    if (fault_hold_) enter_fault();  // the holds end: every drive off, still latched
    return true;
  }
  enter_disabled();
  return true;
}

void Supervisor::enter_disabled() noexcept {
  state_ = SafetyState::kDisabled;
  stop_pending_ = false;
  disable_after_stop_ = false;
  drives_.request_disable();
}

void Supervisor::present(FaultCode code, std::size_t slot, double value) noexcept {
  const std::uint32_t bit = fault_bit(code);
  if ((present_[slot] & bit) == 0) present_value_[slot][bit_index(code)] = value;
  present_[slot] |= bit;
}

void Supervisor::raise(FaultCode code, std::size_t slot, hal::TimeNs t_ns, double value, StopCategory category,
                       ChannelDiagnosis diagnosis, SupervisorVerdict& v) noexcept {
  const FaultRecord r{code, slot == kRobotSlot ? std::int8_t{-1} : static_cast<std::int8_t>(slot),
                      t_ns, value, category, diagnosis};
  log_.push(r);
  if (first_fault_.code == FaultCode::kNone) first_fault_ = r;
  fault_bits_ |= fault_bit(code);
  if (!v.new_fault) {
    v.fault = code;
    v.fault_joint = r.joint;
  }
  v.new_fault = true;
}

double Supervisor::age_s(hal::TimeNs now_ns, std::size_t j) const noexcept {
  return have_sample_[j] ? 1e-9 * static_cast<double>(now_ns - last_sample_ns_[j])
                         : std::numeric_limits<double>::infinity();
}

void Supervisor::observe_channels(const SupervisorInput& in) noexcept {
  const hal::Feedback* fb = in.feedback;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    diagnosis_[j] = ChannelDiagnosis::kNotApplicable;
    diagnosed_code_[j] = FC::kNone;
    if (fb == nullptr) continue;
    const hal::JointFeedback& f = fb->joints[j];
    const JointSafetyLimits& l = limits_.joints[j];
    const auto ji = static_cast<Eigen::Index>(j);
    bool jumped = false;
    if (f.fresh) {
      if (have_sample_[j]) {
        // Counts wrap as int32: the difference modulo 2^32 is the true step.
        const auto step = static_cast<std::int32_t>(static_cast<std::uint32_t>(f.encoder_counts) -
                                                    static_cast<std::uint32_t>(last_counts_[j]));
        const double step_rad = static_cast<double>(step) / geometry_.counts_per_joint_rad[j];
        if (configured_ && std::fabs(step_rad) > l.encoder_jump_max_rad) {
          present(FC::kEncoderJump, j, step_rad);
          jumped = true;
        }
      }
      last_counts_[j] = f.encoder_counts;
      last_sample_ns_[j] = f.sample_time_ns;
      have_sample_[j] = true;
    }
    if (!geometry_.joint_sensors.present) continue;
    // The cross-check always compares with the motor encoder's reading (in.state), also for a
    // joint that runs on its joint sensor: the condition stays on record for reset and enable.
    const double qm = in.state.q_rad[ji];
    const double qdm = in.state.qd_rad_s[ji];
    const bool prior_mismatch = joint_sensor_[j].verdict().mismatch;
    const bool prior_lost = joint_sensor_[j].verdict().lost;
    const hal::TimeNs motor_t = f.fresh ? f.sample_time_ns : in.now_ns;
    const JointSensorCheck::Verdict& js = joint_sensor_[j].update(in.now_ns, f, qm, qdm, motor_t);
    const JointSensorJoint& g = geometry_.joint_sensors.joints[j];
    if (f.fresh && f.joint_sensor_fresh && f.joint_sensor_ok) {
      const double skew_s = 1e-9 * static_cast<double>(f.joint_sensor_time_ns - motor_t);
      evidence_[j].sample(joint_sensor_angle_rad(g, f.joint_sensor_raw), joint_sensor_resolution_rad(g),
                          f.encoder_counts, qm + qdm * skew_s, 1e-9 * static_cast<double>(f.joint_sensor_time_ns));
    }
    if (js.lost) {
      present(FC::kJointSensorLost, j, js.lost_age_s);
    } else if (js.mismatch) {
      present(FC::kJointSensorMismatch, j, js.mismatch_rad);
    }
    // A new condition of a joint that still has both channels: which one failed? (A joint
    // already on one channel, or cut, has nothing left to choose.)
    if (failed_[j] != PositionChannel::kNone || (cut_ & joint_mask(j)) != 0) continue;
    const bool sensor_state_ok = std::isfinite(in.joint_sensor_q_rad[ji]) && std::isfinite(in.joint_sensor_qd_rad_s[ji]);
    if (jumped && (recorded_[j] & fault_bit(FC::kEncoderJump)) == 0) {
      // The counts stepped beyond any motion: the encoder's. The joint sensor can take over
      // only if it agreed with the encoder up to now and is still there.
      diagnosed_code_[j] = FC::kEncoderJump;
      diagnosis_[j] = prior_mismatch || prior_lost || js.lost || !sensor_state_ok ? ChannelDiagnosis::kOtherChannelInDoubt
                                                                                 : ChannelDiagnosis::kMotorEncoderJump;
    } else if (js.lost && (recorded_[j] & fault_bit(FC::kJointSensorLost)) == 0) {
      diagnosed_code_[j] = FC::kJointSensorLost;
      diagnosis_[j] = prior_mismatch ? ChannelDiagnosis::kOtherChannelInDoubt : ChannelDiagnosis::kJointSensorLost;
    } else if (js.mismatch && (recorded_[j] & fault_bit(FC::kJointSensorMismatch)) == 0) {
      diagnosed_code_[j] = FC::kJointSensorMismatch;
      const DiagnosisLimits dl{g.tolerance_rad, l.velocity_max_rad_s * limits_.overspeed_factor,
                               joint_sensor_resolution_rad(g)};
      diagnosis_[j] = diagnose_mismatch(evidence_[j].evidence(), dl);
      // The joint sensor takes over only with a state of its own.
      if (channel_named(diagnosis_[j]) == PositionChannel::kMotorEncoder && !sensor_state_ok) {
        diagnosis_[j] = ChannelDiagnosis::kOtherChannelInDoubt;
      }
    }
  }
}

void Supervisor::observe(const SupervisorInput& in) noexcept {
  present_ = {};
  overpowered_ = 0;
  advisories_ = 0;
  const hal::Feedback* fb = in.feedback;
  const bool tracking_meaningful =
      state_ == SafetyState::kEnabled || state_ == SafetyState::kRunning;
  const double frac = limits_.advisory_fraction;

  if (in.estop || (fb != nullptr && fb->estop_pressed)) present(FC::kEstop, kRobotSlot, 1.0);
  if (in.consecutive_overruns > 0) {
    ++counters_.overrun_cycles;
    advisories_ |= advisory::kOverrun;
  }
  if (in.consecutive_overruns >= limits_.max_consecutive_overruns) {
    present(FC::kOverruns, kRobotSlot, static_cast<double>(in.consecutive_overruns));
  } else if (in.overruns_in_window >= limits_.max_overruns_in_window) {
    // Negative: the window's count (a reader tells the two rules apart by the sign).
    present(FC::kOverruns, kRobotSlot, -static_cast<double>(in.overruns_in_window));
  }
  if (fb != nullptr) {
    // Per class (hal/socketcan/README.md "Error frames"): advisories are counted and shown,
    // never faults by number; the conditions the backend reports as link faults are.
    counters_.link_errors += fb->link_errors;
    if (fb->link_errors > 0) advisories_ |= advisory::kLinkErrors;
    if ((fb->link_faults & hal::link_fault::kBusOff) != 0) present(FC::kBusOff, kRobotSlot, 1.0);
    if ((fb->link_faults & hal::link_fault::kNoAck) != 0) present(FC::kNoDriveOnBus, kRobotSlot, 1.0);
    if ((fb->link_faults & hal::link_fault::kTransport) != 0) present(FC::kBusError, kRobotSlot, 1.0);
  }

  // The controller saw a non-finite input and zeroed its output: still a fault, the cause
  // (estimator, reference) must not pass silently.
  if (in.output.non_finite) {
    present(FC::kNonFiniteOutput, kRobotSlot, std::numeric_limits<double>::quiet_NaN());
  }

  const double dt_s =
      have_prev_now_ ? 1e-9 * static_cast<double>(in.now_ns - prev_now_ns_) : 0.0;
  prev_now_ns_ = in.now_ns;
  have_prev_now_ = true;

  observe_channels(in);

  bool within_soft = true;
  bool any_stale = false;
  // Fault 14 is asked while the drives follow the controller: not while enabling (zero duty,
  // the limb sags until the enable completes: no reaction but a cut of every joint exists
  // then), nor in a stop or a hold (already the reaction it calls for).
  const bool predict_coast = state_ == SafetyState::kEnabled || state_ == SafetyState::kRunning;
  // A joint whose motor encoder failed (before, or found in this cycle) is checked on its
  // joint sensor: the limits, speeds, coast and tracking of the encoder's reading are its
  // failure's.
  Vec3 checked_qd = in.state.qd_rad_s;
  checked_q_ = in.state.q_rad;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto ji = static_cast<Eigen::Index>(j);
    if (failed_[j] == PositionChannel::kMotorEncoder || channel_named(diagnosis_[j]) == PositionChannel::kMotorEncoder) {
      checked_q_[ji] = in.joint_sensor_q_rad[ji];
      checked_qd[ji] = in.joint_sensor_qd_rad_s[ji];
    }
  }
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const JointSafetyLimits& l = limits_.joints[j];
    const auto ji = static_cast<Eigen::Index>(j);
    const double q = checked_q_[ji];
    const double qd = checked_qd[ji];

    const bool finite = std::isfinite(in.output.voltage_V[ji]) && std::isfinite(q) &&
                        std::isfinite(qd) && std::isfinite(in.reference.q_rad[ji]) &&
                        std::isfinite(in.reference.qd_rad_s[ji]) &&
                        std::isfinite(in.reference.qdd_rad_s2[ji]);
    if (!finite) {
      // The first offending number, so the log says which signal it was.
      double bad = in.output.voltage_V[ji];
      if (std::isfinite(bad)) bad = std::isfinite(q) ? qd : q;
      present(FC::kNonFiniteOutput, j, bad);
      within_soft = false;
    } else {
      if (q < l.hard_min_rad || q > l.hard_max_rad) present(FC::kHardLimit, j, q);
      if (holding() && (cut_ & joint_mask(j)) == 0) {
        const double moved = q - hold_q_[ji];
        if (std::fabs(moved) > limits_.standstill_window_rad + hold_offset_rad_[ji]) {
          // Who moves it. A drive that pushes its joint the way it goes, by itself and beyond
          // what holding the pose takes, by hold_runaway_Nm or more, is the cause: the hold
          // failed, and cutting it stops that push. Anything else (a drive pushing back at a
          // patient, giving all it has against gravity, giving up support to a leg lifted
          // against gravity, or jostled by the rest of the leg) is the hold overpowered from
          // outside, and the drive is the only resistance the joint has left. What holding
          // takes: the model's gravity at the pose (the rest of the leg may have moved), else
          // the torque when the hold began.
          const double away = moved > 0.0 ? 1.0 : -1.0;
          const double tau_hold =
              coast_.configured() ? coast_.holding_torque_Nm(j, checked_q_) : hold_torque_Nm_[ji];
          const double along_Nm = std::fmin(in.state.torque_Nm[ji] * away, (in.state.torque_Nm[ji] - tau_hold) * away);
          const bool overpowered = along_Nm < limits_.hold_runaway_Nm;
          if (overpowered) overpowered_ |= joint_mask(j);
          present(overpowered ? FC::kHoldOverpowered : FC::kHoldMotion, j, moved);
        }
      }
      // Fault 14: where the joint would coast to if its drive were cut now.
      if (predict_coast && qd != 0.0) {
        double reach = q + qd * l.brake_time_s;
        if (coast_.configured()) {
          // Slower than the stiction band the joint is at rest (the estimate's noise).
          reach = q;
          if (std::fabs(qd) > coast_.rest_band_rad_s()) {
            const CoastPrediction c = coast_.predict(j, checked_q_, checked_qd, CoastExtent::kFirstTurn);
            reach = qd > 0.0 ? c.q_max_rad : c.q_min_rad;
            if ((qd > 0.0 && reach > l.hard_max_rad) || (qd < 0.0 && reach < l.hard_min_rad)) {
              // The motion's doing only if the same pose at rest, cut, would stay inside: where
              // gravity alone would sink a cut joint past the limit (a limb held near it) the
              // hazard is the pose's, which holding with power already answers, and a joint
              // sagging onto its hold (the enable's first cycles) is no predicted breach.
              const CoastPrediction r = coast_.predict(j, checked_q_, Vec3::Zero(), CoastExtent::kFirstTurn);
              const double sink = qd > 0.0 ? r.q_max_rad : r.q_min_rad;
              if ((qd > 0.0 && sink > l.hard_max_rad) || (qd < 0.0 && sink < l.hard_min_rad)) reach = q;
            }
          }
        }
        if ((qd > 0.0 && reach > l.hard_max_rad) || (qd < 0.0 && reach < l.hard_min_rad)) {
          present(FC::kHardLimitPredicted, j, reach);
        }
      }
      if (q < l.soft_min_rad || q > l.soft_max_rad) {
        present(FC::kSoftLimit, j, q);
        within_soft = false;
      } else if (q < l.soft_min_rad + limits_.soft_limit_approach_rad ||
                 q > l.soft_max_rad - limits_.soft_limit_approach_rad) {
        advisories_ |= advisory::kSoftLimitApproach;
      }
      const double speed = std::fabs(qd);
      if (speed > l.velocity_max_rad_s * limits_.overspeed_factor) present(FC::kOverspeed, j, qd);
      if (speed > l.velocity_max_rad_s) {
        present(FC::kVelocityLimit, j, qd);
      } else if (speed > frac * l.velocity_max_rad_s) {
        advisories_ |= advisory::kVelocityNearLimit;
      }
      if (tracking_meaningful) {
        const double e = in.reference.q_rad[ji] - q;
        const double limit = tracking_limit_rad(l, in.guidance);
        if (std::fabs(e) > limit) {
          present(FC::kTrackingError, j, e);
        } else if (std::fabs(e) > frac * limit) {
          advisories_ |= advisory::kTrackingErrorNear;
        }
      }
    }

    if (fb == nullptr) {
      any_stale = true;
      present(FC::kStaleFeedback, j, age_s(in.now_ns, j));
      continue;
    }
    const hal::JointFeedback& f = fb->joints[j];

    // Written so that a NaN current trips the check.
    const double i_A = static_cast<double>(f.current_A);
    winding_[j].update(i_A, dt_s);
    if (winding_[j].over()) present(FC::kWindingTemperature, j, winding_[j].temperature_C());
    if (!(std::fabs(i_A) <= l.current_max_A)) {
      present(FC::kOvercurrent, j, i_A);
    } else if (std::fabs(i_A) > frac * l.current_max_A) {
      advisories_ |= advisory::kCurrentNearLimit;
    }

    if (!f.fresh) any_stale = true;
    // With joint sensors the cross-check catches a frozen motor encoder from the joint's own
    // angle; the back-EMF heuristic is left to boards without them, because it trusts the
    // described motor (a winding 30 % hotter than described reads as motion and false-trips),
    // and to a joint whose joint sensor has failed (it has no second channel left).
    const bool no_second_channel = !geometry_.joint_sensors.present || failed_[j] == PositionChannel::kJointSensor;
    if (armed() && no_second_channel && (cut_ & joint_mask(j)) == 0) {
      frozen_[j].update(f.fresh, f.encoder_counts, in.reference.qd_rad_s[ji],
                        in.state.current_A[ji], applied_V_[ji], dt_s);
    } else {
      frozen_[j].reset();
    }
    if (frozen_[j].frozen()) {
      // The value is the travel the back-EMF saw (rad), or the unchanged cycles without a model.
      present(FC::kEncoderFrozen, j,
              frozen_[j].cross_checked() ? frozen_[j].back_emf_motion_rad()
                                         : static_cast<double>(frozen_[j].unchanged_cycles()));
    }
    if (!have_sample_[j] || in.now_ns - last_sample_ns_[j] > limits_.stale_timeout_ns) {
      present(FC::kStaleFeedback, j, age_s(in.now_ns, j));
    }

    const bool drive_faulted = f.faults != 0 || (f.status & hal::status::kFault) != 0;
    if (drive_faulted) advisories_ |= advisory::kDriveFaultBits;
    const bool dropped_enable = drives_.phase() == DriveEnableSequencer::Phase::kEnabled &&
                                (cut_ & joint_mask(j)) == 0 && (f.status & hal::status::kEnabled) == 0;
    if (drive_faulted || (armed() && dropped_enable)) {
      present(FC::kDriveFault, j, static_cast<double>(f.faults));
    }
    // Commanded off (its enable bit low since off_since_ns_) and still reporting enabled past
    // the enable timeout: a drive that does not obey its disable. Checked every cycle, in
    // every state, for as long as it lasts, never given up on.
    if (!commanded_on_[j] && (f.status & hal::status::kEnabled) != 0 &&
        in.now_ns - off_since_ns_[j] > limits_.enable_timeout_ns) {
      present(FC::kDriveNotDisabled, j, static_cast<double>(f.status));
    }
  }
  if (any_stale) ++counters_.stale_cycles;
  last_within_soft_ = within_soft;
  if (drives_.phase() == DriveEnableSequencer::Phase::kEnabling) advisories_ |= advisory::kEnabling;
}

SupervisorVerdict Supervisor::update(const SupervisorInput& in) noexcept {
  SupervisorVerdict v;
  ++counters_.cycles;
  const bool armed_at_start = armed();
  const bool enabling = state_ == SafetyState::kDisabled &&
                        drives_.phase() == DriveEnableSequencer::Phase::kEnabling;

  if (state_ == SafetyState::kStopping && stop_pending_) {
    stop_pending_ = false;
    stop_started_ns_ = in.now_ns;
    stop_started_cycle_ = counters_.cycles;
    v.begin_controlled_stop = true;
  }

  observe(in);

  const std::uint32_t raisable = kAlways | (armed_at_start || enabling ? kPowered : 0u) |
                                 (armed_at_start ? kArmed : 0u) |
                                 (state_ == SafetyState::kDisabled ? kAtRest : 0u);
  bool immediate = false;   // category 0 on every joint
  bool controlled = false;  // a controlled stop (category 1 or 2, or the others of a joint cut)
  bool from_measured = false;
  std::uint8_t cut_now = 0;    // category 0 on these joints only
  std::uint8_t cut_after = 0;  // category 1: these joints lose power once the stop is over
  std::array<std::uint32_t, kSlots> fresh_edges{};
  for (std::size_t s = 0; s < kSlots; ++s) {
    // A joint already cut has no power left to react with: its conditions still count (for
    // reset and enable), but they are not raised again as faults — except its drive staying
    // enabled, which is about the cut itself not taking effect.
    const bool cut = s != kRobotSlot && (cut_ & joint_mask(s)) != 0;
    std::uint32_t maskable = cut ? fault_bit(FC::kDriveNotDisabled) : ~0u;
    if (s != kRobotSlot) {
      // A failed channel's checks raise nothing once the joint runs on the other one (the
      // same for the checks of the channel named in this cycle, but the one that named it).
      maskable &= ~channel_checks(failed_[s]);
      maskable &= ~(channel_checks(channel_named(diagnosis_[s])) & ~fault_bit(diagnosed_code_[s]));
    }
    fresh_edges[s] = present_[s] & raisable & ~recorded_[s] & maskable;
    recorded_[s] = (recorded_[s] | fresh_edges[s]) & present_[s];
  }
  // A joint that something else cuts in this cycle (or every joint: a robot-wide cut, or no
  // powered state to hold from) is not held on a channel, whatever the diagnosis says.
  std::uint8_t cut_anyway = armed_at_start && state_ != SafetyState::kFault ? 0 : kAllJointsMask;
  for (std::size_t s = 0; s < kSlots; ++s) {
    for (FC code : kRaiseOrder) {
      if ((fresh_edges[s] & fault_bit(code)) == 0 || stop_category(code) != StopCategory::k0) continue;
      if (s == kRobotSlot || fault_scope(code) != FaultScope::kFaultyJoint) {
        cut_anyway = kAllJointsMask;
      } else if (!is_channel_code(code) || diagnosed_code_[s] != code ||
                 channel_named(diagnosis_[s]) == PositionChannel::kNone) {
        cut_anyway |= joint_mask(s);
      }
    }
  }
  const DriveEnableSequencer::Poll p = drives_.poll(in.now_ns, in.feedback);
  if (p.timed_out) cut_anyway = kAllJointsMask;
  bool switched_to_sensor = false;  // a joint's state changes channel in this verdict
  for (FC code : kRaiseOrder) {
    const std::uint32_t bit = fault_bit(code);
    for (std::size_t k = 0; k < kSlots; ++k) {
      const std::size_t slot = (k + kRobotSlot) % kSlots;  // robot, hip, knee, ankle
      if ((fresh_edges[slot] & bit) == 0) continue;
      const bool joint_scoped = fault_scope(code) == FaultScope::kFaultyJoint && slot != kRobotSlot;
      // Once latched and holding, anything further means the hold itself is in doubt: it is
      // cut at once in its scope, whatever its own category.
      // An overpowered hold is the exception: it is the hold still at work, and so is a joint
      // it lets be pushed on past a limit or fast while its drive pushes back: cutting would
      // hand the joint to what overpowers it.
      const bool overpowered = slot != kRobotSlot && (overpowered_ & joint_mask(slot)) != 0 && is_motion_code(code);
      StopCategory cat = state_ != SafetyState::kFault ? stop_category(code)
                         : overpowered                 ? StopCategory::k2
                                                       : StopCategory::k0;
      ChannelDiagnosis diag = ChannelDiagnosis::kNotApplicable;
      if (joint_scoped && is_channel_code(code) && geometry_.joint_sensors.present) {
        diag = diagnosed_code_[slot] == code ? diagnosis_[slot] : ChannelDiagnosis::kOtherChannelInDoubt;
        const PositionChannel named = channel_named(diag);
        if ((cut_anyway & joint_mask(slot)) == 0 && named != PositionChannel::kNone) {
          cat = stop_category(code, named);
          failed_[slot] = named;
          from_measured = true;
          switched_to_sensor = switched_to_sensor || named == PositionChannel::kMotorEncoder;
        }
      }
      raise(code, slot, in.now_ns, present_value_[slot][bit_index(code)], cat, diag, v);
      if (cat == StopCategory::k0) {
        if (joint_scoped) {
          cut_now |= joint_mask(slot);
        } else {
          immediate = true;
        }
      } else {
        controlled = true;
        if (cat == StopCategory::k1) cut_after |= joint_scoped ? joint_mask(slot) : kAllJointsMask;
        // Tracking error: the patient resists the reference. Predicted hard-limit crossing:
        // the joint's own motion carries it there, wherever the reference is.
        if (code == FC::kTrackingError || code == FC::kHardLimitPredicted) from_measured = true;
      }
    }
  }

  if (p.timed_out) {
    raise(FC::kDriveEnableTimeout, static_cast<std::size_t>(p.joint), in.now_ns,
          static_cast<double>(p.status), StopCategory::k0, ChannelDiagnosis::kNotApplicable, v);
    immediate = true;
  }

  // Only a powered state can keep some joints up: from DISABLED (enabling, at rest) any fault
  // is a fault of every joint.
  const bool any_fault = immediate || controlled || cut_now != 0;
  if (immediate || (any_fault && !armed_at_start)) {
    enter_fault();
  } else if (any_fault) {
    latched_ = true;
    cut_ |= cut_now;
    cut_after_stop_ |= cut_after;
    if (cut_ == kAllJointsMask) {
      enter_fault();
    } else if (state_ == SafetyState::kEnabled || state_ == SafetyState::kRunning) {
      // A controlled stop of the whole reference (it is one trajectory); the cut joints are
      // already off, the category-1 ones go off at its end, the rest hold.
      state_ = SafetyState::kStopping;
      stop_pending_ = false;
      stop_started_ns_ = in.now_ns;
      stop_started_cycle_ = counters_.cycles;
      v.begin_controlled_stop = true;
      v.stop_from_measured = from_measured;
    }
    // Already STOPPING (an operator's stop, or an earlier fault): the stop goes on and ends in
    // FAULT. Already holding in FAULT: the cut is all there is to do.
  }

  if (state_ == SafetyState::kDisabled && p.became_enabled && !latched_) {
    state_ = SafetyState::kEnabled;
  }
  if (state_ == SafetyState::kStopping && !v.begin_controlled_stop) {
    const bool reference_at_rest = in.stop_finished && counters_.cycles > stop_started_cycle_;
    const bool deadline = in.now_ns - stop_started_ns_ >= seconds_to_ns(limits_.stop_time_s);
    if (reference_at_rest || deadline) {
      if (latched_) {
        cut_ |= cut_after_stop_;
        if (cut_ == kAllJointsMask) {
          enter_fault();
        } else {
          enter_fault_holding(in);
        }
      } else if (disable_after_stop_) {
        enter_disabled();
      } else {
        state_ = SafetyState::kEnabled;
      }
    }
  }

  // A stop that was about to begin is moot once the drives are off.
  if (state_ == SafetyState::kFault) v.begin_controlled_stop = false;
  v.drives_enabled = drives_.commanded_enabled();
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    v.joint_enabled[j] = v.drives_enabled && (cut_ & joint_mask(j)) == 0;
    if (commanded_on_[j] && !v.joint_enabled[j]) off_since_ns_[j] = in.now_ns;
    commanded_on_[j] = v.joint_enabled[j];
  }
  // A state that became permissive in this cycle passes output from the next one: the
  // checks of this cycle ran under the stricter state.
  bool non_finite = false;
  for (std::uint32_t b : present_) non_finite = non_finite || (b & fault_bit(FC::kNonFiniteOutput)) != 0;
  // The verdict that cuts a joint passes no output to any joint: this cycle's output was
  // computed from the measurement now in doubt (a model-based controller couples one joint's
  // estimate into the others' torques). One period of zero duty, the enable bits held.
  // So does the verdict that moves a joint onto its joint sensor: the controller saw the
  // failed encoder's reading.
  v.output_allowed =
      armed() && armed_at_start && v.drives_enabled && !non_finite && cut_now == 0 && !switched_to_sensor;
  // What the drives apply until the next update: the output, or zero duty (shorted terminals)
  // on bridges known to be on; unknown otherwise (an open bridge shows the back-EMF).
  for (Eigen::Index j = 0; j < 3; ++j) {
    const bool bridges_on = v.joint_enabled[static_cast<std::size_t>(j)] && armed_at_start && armed();
    applied_V_[j] = !bridges_on ? std::numeric_limits<double>::quiet_NaN()
                    : v.output_allowed ? in.output.voltage_V[j]
                                       : 0.0;
  }
  v.state = state_;
  return v;
}

}  // namespace llrr::firmware
