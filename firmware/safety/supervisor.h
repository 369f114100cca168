#pragma once
// The safety supervisor: runs every cycle after the controller and before the write, and
// decides whether the controller's output may reach the drives. This header is the contract
// between the supervisor and the loop: extend it, don't rename.
// The fault table and the state machine are in firmware/safety/README.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "firmware/control/control_types.h"
#include "firmware/safety/coast_prediction.h"
#include "firmware/safety/channel_diagnosis.h"
#include "firmware/safety/drive_enable.h"
#include "firmware/safety/fault_codes.h"
#include "firmware/safety/fault_log.h"
#include "firmware/safety/frozen_encoder.h"
#include "firmware/safety/winding_thermal.h"
#include "firmware/referencing/joint_sensor_check.h"
#include "hal/types.h"

namespace llrr::firmware {

// Whether reset() is refused while this code's condition is still present (README: "Reset").
bool fault_blocks_reset(FaultCode code) noexcept;

struct JointSafetyLimits;
// The tracking-error limit (corridor half-width around the reference) of a joint at guidance
// fraction g (1 = full guidance, the robot leads; 0 = transparent, the patient leads):
//   e + (1 - g) * max(c - e, 0),  e = tracking_error_max_rad, c = tracking_corridor_rad,
// g clamped to [0, 1] and a non-finite g read as 1 (the tightest). Real-time.
double tracking_limit_rad(const JointSafetyLimits& limits, double guidance) noexcept;

enum class SafetyState : std::uint8_t {
  kDisabled = 0,  // drives disabled, states readable, no commands
  kEnabled = 1,   // drives enabled, holding the current pose
  kRunning = 2,   // following the exercise
  kStopping = 3,  // controlled stop in progress (soft-stop reference), then disable
  kFault = 4,     // latched: drives disabled, until reset()
};
const char* safety_state_name(SafetyState s) noexcept;

struct JointSafetyLimits {
  double soft_min_rad = -1.0, soft_max_rad = 1.0;  // crossing: controlled stop
  double hard_min_rad = -1.2, hard_max_rad = 1.2;  // crossing: immediate disable
  double velocity_max_rad_s = 3.0;
  double current_max_A = 10.0;
  double tracking_error_max_rad = 0.1;
  // Half-width of the corridor around the reference at 0 % guidance, where the patient leads
  // (the impedance controller is transparent): the tracking-error limit widens linearly from
  // tracking_error_max_rad at full guidance to this at none (tracking_limit_rad()). At or
  // below tracking_error_max_rad (the default 0): no widening, the limit is the same at every
  // guidance level.
  double tracking_corridor_rad = 0.0;
  double encoder_jump_max_rad = 0.05;  // per sample; above this a step is implausible
  // A linear coast envelope, q + qd * brake_time_s. Fault 14 uses it only on a supervisor
  // configured without a model (JointGeometry::coast_model absent); with one, fault 14 asks the
  // gravity-aware coast prediction (coast_prediction.h) instead. It stays the limit-aware
  // controlled stop's envelope (SoftStopJointBound::brake_time_s): the room the stop keeps
  // for a joint cut on its way by another fault (firmware/safety/README.md, "Hard limit").
  double brake_time_s = 0.1;
};

struct SafetyLimits {
  std::array<JointSafetyLimits, hal::kJointCount> joints{};
  int max_consecutive_overruns = 5;   // N missed start times in a row ...
  int max_overruns_in_window = 10;    // ... or M missed within the last W cycles
  int overrun_window_cycles = 1000;   // W (at most OverrunWindow::kMaxCycles)
  int frozen_encoder_cycles = 20;       // unchanged counts while |qd_ref| is clearly nonzero
  double frozen_min_ref_speed_rad_s = 0.05;
  // ...and the back-EMF shows the joint moved more than this meanwhile (frozen_encoder.h):
  // a joint that really stands still (stiction, a patient holding it) is not an encoder fault.
  double frozen_min_motion_rad = 0.005;
  hal::TimeNs stale_timeout_ns = 3'000'000;  // no fresh sample for this long
  hal::TimeNs enable_timeout_ns = 200'000'000;
  double stop_time_s = 0.3;              // a controlled stop must finish within this
  // A joint holding with power after a fault (stop category 2, or one of the joints a
  // joint-scope cut leaves powered) that gets further than this from its hold target than it
  // was when the hold began is cut (kHoldMotion, category 0): something (a patient, gravity
  // past the torque caps) is moving it against the hold.
  double standstill_window_rad = 0.035;
  // A held joint out of its window whose drive pushes it the way it goes, by itself and by at
  // least this much beyond what holding the pose takes, is moved by its own drive: the hold
  // failed (kHoldMotion: cut). Otherwise something outside overpowers the hold (kHoldOverpowered:
  // it stays held). 5 N m: well above the few N m a hold gives when the rest of the leg jostles
  // it, a fifth of the hip's or a third of the ankle's torque cap, which a runaway reaches.
  double hold_runaway_Nm = 5.0;
  double overspeed_factor = 1.5;         // |qd| above factor * velocity_max: immediate disable
  double advisory_fraction = 0.8;        // "near the limit" advisories above this fraction
  double soft_limit_approach_rad = 0.05;  // advisory band inside the soft limits
  // Winding temperature estimate per motor (winding_thermal.h), from the measured current and
  // the motor's resistance (JointGeometry::motors); the same settings for every motor.
  WindingThermalSettings winding{};
};

// What the supervisor needs of the drive train to read raw encoder data.
struct JointGeometry {
  // Motor-side counts per radian of joint motion (lines * 4 * gear ratio / 2 pi); the sign
  // does not matter to the checks.
  std::array<double, hal::kJointCount> counts_per_joint_rad{};
  // The drive train for the frozen-encoder back-EMF cross-check (robot description's drives).
  // Left at zero, unchanged counts alone decide (see frozen_encoder.h).
  std::array<MotorModel, hal::kJointCount> motors{};
  // The joint-side sensors, for the cross-check against the (referenced) motor encoders;
  // present = false: the board has none, nothing is cross-checked.
  JointSensorGeometry joint_sensors{};
  // The controller's model (the robot description with the patient's leg) and what a disabled
  // bridge does (board backend.plant.disabled_bridge: brake = shorted windings, float = open):
  // fault 14 predicts where a joint would coast to if its drive were cut now, with gravity,
  // the shorted windings' braking and friction (coast_prediction.h). Absent: the linear
  // q + qd * brake_time_s.
  std::optional<sim::RobotParams> coast_model;
  bool disabled_bridge_brakes = true;
};

// Everything the supervisor looks at in one cycle.
struct SupervisorInput {
  hal::TimeNs now_ns = 0;
  const hal::Feedback* feedback = nullptr;  // raw drive data (counts, status, faults, fresh)
  JointState state;                         // estimated from the motor encoders
  // Each joint's angle and velocity from its joint sensor alone (JointSensorEstimator; NaN
  // while it has no sample; ignored on a board without joint sensors). A joint whose motor
  // encoder has failed (failed_channel()) is checked on these from the cycle that finds it.
  Vec3 joint_sensor_q_rad = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 joint_sensor_qd_rad_s = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Reference reference;                      // what the controller was asked to follow
  ControlOutput output;                     // what the controller wants to send
  int consecutive_overruns = 0;
  int overruns_in_window = 0;               // missed start times within the last W cycles
  bool estop = false;                       // OR-ed with feedback->estop_pressed
  // The controller's guidance level this cycle as a fraction (JointController::
  // guidance_fraction(): 1 for a controller that always leads): the tracking-error limit
  // follows it (tracking_limit_rad()).
  double guidance = 1.0;
  // The soft-stop reference has come to rest (ReferenceSource::finished): a controlled
  // stop may end before stop_time_s.
  bool stop_finished = false;
};

struct FaultRecord {
  FaultCode code = FaultCode::kNone;
  std::int8_t joint = -1;  // 0..2, or -1 when not joint-specific
  hal::TimeNs t_ns = 0;
  double value = 0.0;      // the offending measurement (SI), for the log
  // The reaction applied: stop_category(code), or for codes 21/24/25 on a board with joint
  // sensors stop_category(code, failed channel) when the diagnosis names one.
  StopCategory category = StopCategory::k0;
  // Codes 21/24/25 on a board with joint sensors: which channel the data show failed, or why
  // they cannot tell (kNotApplicable for every other code).
  ChannelDiagnosis diagnosis = ChannelDiagnosis::kNotApplicable;
};

// What the loop must do this cycle.
struct SupervisorVerdict {
  bool drives_enabled = false;     // enable bits to send (each joint's: and joint_enabled)
  // Per joint: false for a joint cut by a joint-scope fault while the others stay powered.
  std::array<bool, hal::kJointCount> joint_enabled{true, true, true};
  bool output_allowed = false;     // pass the controller output; else zero duty
  bool begin_controlled_stop = false;  // switch the reference to a soft stop now
  // With begin_controlled_stop: the stop must come to rest from the *measured* state, not
  // continue from the reference's (a tracking error means the patient is resisting the
  // reference: going on towards it would push against them).
  bool stop_from_measured = false;
  bool new_fault = false;
  FaultCode fault = FaultCode::kNone;  // the first fault raised this cycle
  std::int8_t fault_joint = -1;        // its joint (-1: robot-wide)
  SafetyState state = SafetyState::kDisabled;  // after this cycle
};

// "Limit active" indications: not faults, never latched, recomputed every cycle.
namespace advisory {
inline constexpr std::uint32_t kSoftLimitApproach = 1u << 0;  // within the approach band
inline constexpr std::uint32_t kVelocityNearLimit = 1u << 1;
inline constexpr std::uint32_t kCurrentNearLimit = 1u << 2;
inline constexpr std::uint32_t kTrackingErrorNear = 1u << 3;
inline constexpr std::uint32_t kOverrun = 1u << 4;            // this cycle overran
inline constexpr std::uint32_t kLinkErrors = 1u << 5;         // bus advisories this cycle (Feedback::link_errors)
inline constexpr std::uint32_t kDriveFaultBits = 1u << 6;     // a drive shows fault bits
inline constexpr std::uint32_t kEnabling = 1u << 7;           // enable sequence in progress
}  // namespace advisory

// Why request_enable() would be refused now: the first cause found, in this order.
enum class EnableRefusal : std::uint8_t {
  kNone = 0,
  kNotConfigured,
  kLatched,            // a fault is latched (before the first enable: a fault at power-up)
  kBusy,               // not DISABLED, or the enable sequence is already running
  kCondition,          // a reset-blocking condition is present (e-stop, stale feedback...)
  kNoFeedback,         // the drive of `joint` has never reported
  kOutsideSoftLimits,  // `joint` is outside its soft limits (value: its angle, rad)
};

struct EnableBlock {
  EnableRefusal why = EnableRefusal::kNone;
  FaultCode code = FaultCode::kNone;  // kLatched: the first fault; kCondition: the condition
  std::int8_t joint = -1;
  double value = 0.0;  // the offending measurement (SI), as in FaultRecord
};

struct SupervisorCounters {
  std::uint64_t cycles = 0;
  std::uint64_t overrun_cycles = 0;      // cycles that came in with consecutive_overruns > 0
  std::uint64_t link_errors = 0;         // sum of Feedback::link_errors
  std::uint64_t stale_cycles = 0;        // cycles with at least one joint not fresh
  std::uint32_t refused_requests = 0;
  std::uint32_t resets = 0;
};

class Supervisor {
 public:
  static constexpr std::size_t kFaultLogCapacity = 32;

  // Non-real-time. Accepted only while DISABLED (not enabling) or in FAULT, and only for
  // consistent limits (finite, hard_min < soft_min < soft_max < hard_max, positive limits,
  // positive counts per rad). Until configured, request_enable() is refused.
  bool configure(const SafetyLimits& limits, const JointGeometry& geometry) noexcept;

  // Operator commands: call from the loop thread between cycles (never concurrently with
  // update()). Each returns whether it was accepted; a refused request changes nothing.
  // DISABLED -> (enable sequence) -> ENABLED. Refused when latched, unconfigured, or the last
  // cycle saw a reset-blocking condition (e-stop, stale data...) or a joint outside its soft
  // limits (move the limb back by hand: the drives are back-drivable when disabled).
  bool request_enable() noexcept;
  // What refuses request_enable() now (why == kNone: it would be accepted). Real-time.
  EnableBlock enable_block() const noexcept;
  bool request_run() noexcept;      // ENABLED -> RUNNING
  bool request_stop() noexcept;     // RUNNING -> STOPPING -> ENABLED (idempotent while STOPPING)
  bool request_disable() noexcept;  // any -> DISABLED (through a controlled stop when RUNNING)
  // Stop category 0 (IEC 60204-1) on an operator's demand: any state but FAULT -> DISABLED at
  // once, no controlled stop first; the disabled bridges short the windings and brake. In a
  // FAULT that still holds joints with power, the holds end (FAULT stays, every drive off).
  bool request_power_off() noexcept;
  // FAULT -> DISABLED, clears the latch (and ends any hold: every drive off). Refused in any
  // other state and while a condition that caused or would cause a fault is still present
  // (see README).
  bool reset() noexcept;

  // Real-time, every cycle: runs the checks, records and latches faults, steps the state
  // machine and the drive-enable sequence. No allocation, no locks, no exceptions.
  SupervisorVerdict update(const SupervisorInput& in) noexcept;

  SafetyState state() const noexcept { return state_; }
  bool latched() const noexcept { return latched_; }
  // FAULT with some joints still powered, holding the pose where their hold began.
  bool holding() const noexcept { return state_ == SafetyState::kFault && fault_hold_; }
  // Whether the controller's output may reach a drive in this state (ENABLED, RUNNING,
  // STOPPING, or a FAULT that holds).
  bool powered() const noexcept { return armed(); }
  // Joints cut by a joint-scope fault since the last reset (bit j = joint j): their enable
  // bits are low while the others may hold. The loop feeds them their measured state as the
  // reference, so a model-based controller does not couple their error into the held joints.
  std::uint8_t cut_joints() const noexcept { return cut_; }
  // The pose the held joints hold: the reference where the stop left it. The loop feeds it
  // (at rest) as the reference while holding(); the standstill monitor measures from it.
  const Vec3& hold_pose() const noexcept { return hold_q_; }
  // Each joint's distance from hold_pose() when the hold began (it widens its window).
  const Vec3& hold_offset() const noexcept { return hold_offset_rad_; }
  // The coast prediction fault 14 uses (unconfigured without JointGeometry::coast_model).
  const CoastPredictor& coast() const noexcept { return coast_; }
  // The position channel of joint j found failed since the last reset (kNone: both trusted).
  // kMotorEncoder: the joint runs on its joint sensor (the loop feeds the controller
  // SupervisorInput::joint_sensor_*; the checks use them); kJointSensor: on its motor encoder,
  // the joint-sensor checks of that joint no longer raise.
  PositionChannel failed_channel(std::size_t j) const noexcept { return failed_[j]; }
  // The fault log since configure(); it survives reset() as a record.
  const FaultRecord* faults() const noexcept { return log_.data(); }
  std::size_t fault_count() const noexcept { return log_.size(); }
  std::uint32_t dropped_fault_count() const noexcept { return log_.dropped(); }
  // The fault that latched the current FAULT (code kNone when not latched).
  FaultRecord first_fault() const noexcept { return first_fault_; }
  // fault_bit() of every code raised since the last reset.
  std::uint32_t fault_bits() const noexcept { return fault_bits_; }
  std::uint32_t advisories() const noexcept { return advisories_; }
  const SupervisorCounters& counters() const noexcept { return counters_; }
  const SafetyLimits& limits() const noexcept { return limits_; }
  // The winding temperature estimates (winding_thermal.h), per joint.
  const WindingThermalEstimator& winding(std::size_t joint) const noexcept { return winding_[joint]; }
  bool configured() const noexcept { return configured_; }

 private:
  // Conditions are kept per joint plus one slot for the robot as a whole (e-stop, bus...).
  static constexpr std::size_t kRobotSlot = hal::kJointCount;
  static constexpr std::size_t kSlots = hal::kJointCount + 1;

  void observe(const SupervisorInput& in) noexcept;
  double age_s(hal::TimeNs now_ns, std::size_t j) const noexcept;  // of joint j's last sample
  void present(FaultCode code, std::size_t slot, double value) noexcept;
  void raise(FaultCode code, std::size_t slot, hal::TimeNs t_ns, double value, StopCategory category,
             ChannelDiagnosis diagnosis, SupervisorVerdict& v) noexcept;
  // The position-channel checks of every joint (encoder jump, joint-sensor cross-check, lost)
  // and, for a new condition, the diagnosis of the failed channel (diagnosis_).
  void observe_channels(const SupervisorInput& in) noexcept;
  void enter_fault() noexcept;
  void enter_disabled() noexcept;
  void enter_fault_holding(const SupervisorInput& in) noexcept;
  bool armed() const noexcept {
    return state_ == SafetyState::kEnabled || state_ == SafetyState::kRunning ||
           state_ == SafetyState::kStopping || (state_ == SafetyState::kFault && fault_hold_);
  }

  SafetyLimits limits_{};
  JointGeometry geometry_{};
  bool configured_ = false;

  SafetyState state_ = SafetyState::kDisabled;
  bool latched_ = false;
  bool disable_after_stop_ = false;
  bool fault_hold_ = false;       // in FAULT: the joints not cut hold with power
  std::uint8_t cut_ = 0;          // joints cut by a joint-scope fault (bit per joint)
  std::uint8_t cut_after_stop_ = 0;  // category-1 joints: cut when the stop is over
  Vec3 hold_q_ = Vec3::Zero();         // the hold target (the reference at the hold's start)
  Vec3 hold_offset_rad_ = Vec3::Zero();  // |measured - target| then: widens the window
  Vec3 hold_torque_Nm_ = Vec3::Zero();   // the measured torque then: what holding the pose takes
  std::uint8_t overpowered_ = 0;         // held joints out of their window, their drives pushing back
  bool stop_pending_ = false;  // a stop was requested between cycles: begins next update
  hal::TimeNs stop_started_ns_ = 0;
  std::uint64_t stop_started_cycle_ = 0;
  DriveEnableSequencer drives_{};

  // Measurement history for the encoder checks.
  std::array<bool, hal::kJointCount> have_sample_{};
  std::array<std::int32_t, hal::kJointCount> last_counts_{};
  std::array<hal::TimeNs, hal::kJointCount> last_sample_ns_{};
  // Each joint's enable bit as last commanded, and since when it has been low.
  std::array<bool, hal::kJointCount> commanded_on_{};
  std::array<hal::TimeNs, hal::kJointCount> off_since_ns_{};
  std::array<FrozenEncoderDetector, hal::kJointCount> frozen_{};
  std::array<JointSensorCheck, hal::kJointCount> joint_sensor_{};
  // The channel diagnosis (channel_diagnosis.h): the evidence at each joint-sensor sample, the
  // channel found failed, and this cycle's diagnosis of a new 21/24/25 condition.
  std::array<ChannelEvidence, hal::kJointCount> evidence_{};
  std::array<PositionChannel, hal::kJointCount> failed_{};
  std::array<ChannelDiagnosis, hal::kJointCount> diagnosis_{};
  std::array<FaultCode, hal::kJointCount> diagnosed_code_{};  // the code diagnosis_ is about
  Vec3 checked_q_ = Vec3::Zero();  // the angles this cycle's checks ran on
  std::array<WindingThermalEstimator, hal::kJointCount> winding_{};
  CoastPredictor coast_{};
  // Terminal voltage applied over the period that ends at the next update (model sign; NaN
  // while the bridges are not known to be on), for the back-EMF cross-check.
  Vec3 applied_V_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  hal::TimeNs prev_now_ns_ = 0;
  bool have_prev_now_ = false;

  // This cycle's conditions (present_) and those already recorded while continuously present
  // (recorded_): a condition is recorded on its rising edge only, so the log is not flooded.
  std::array<std::uint32_t, kSlots> present_{};
  std::array<std::array<double, 32>, kSlots> present_value_{};
  std::array<std::uint32_t, kSlots> recorded_{};
  bool last_within_soft_ = false;

  FixedLog<FaultRecord, kFaultLogCapacity> log_{};
  FaultRecord first_fault_{};
  std::uint32_t fault_bits_ = 0;
  std::uint32_t advisories_ = 0;
  SupervisorCounters counters_{};
};

}  // namespace llrr::firmware
