#pragma once
// One control cycle and the session's lifecycle, free of any backend or clock:
//   estimate -> reference -> controller -> supervisor -> command (+ telemetry record).
// The lifecycle it drives through the supervisor's requests:
//   DISABLED -> enable sequence (polled) -> ENABLED, holding the pose reached -> RUNNING the
//   exercise -> its end (or the session's duration) -> controlled stop -> ENABLED -> the end
//   sequence (a slow move to the rest pose, then the lowering: output ramped to zero while the
//   drives brake, until the leg stands still; firmware/loop/end_sequence.h) -> disable -> done.
//   Any fault latches FAULT; the cycle keeps running (the drives as the reaction
//   leaves them: off, or holding) for an observation epilogue so telemetry and truth show
//   the aftermath, then powers off any joint still holding and reports done.
// Real-time: step() never allocates, locks, blocks or throws; the only virtual calls are the
// controller's and the reference source's.
#include <array>
#include <cstdint>

#include "firmware/control/joint_controller.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/estimation/joint_sensor_estimator.h"
#include "firmware/loop/end_sequence.h"
#include "firmware/exercise/reference_source.h"
#include "firmware/referencing/joint_sensor_geometry.h"
#include "firmware/trajectory/soft_stop.h"
#include "firmware/safety/supervisor.h"
#include "firmware/telemetry/telemetry_record.h"
#include "hal/types.h"

namespace llrr::firmware {

struct CyclePlan {
  double period_s = 0.001;
  double supply_V = 24.0;
  std::array<int, hal::kJointCount> direction{1, 1, 1};  // drive mounting signs (duty = dir * U / supply)
  double settle_s = 0.2;      // hold after enabling before the exercise starts
  double duration_s = 0.0;    // > 0: stop the exercise (softly) this long after the session start
  // Keep cycling after a fault latches (drives as the reaction leaves them), for the record
  // (SessionOptions::observe_after_fault_s).
  double epilogue_s = 0.2;
  double disable_timeout_s = 1.0;
  // How long the drives may take to show a healthy, fresh sample before enabling is refused
  // (a late first answer on a busy bus must not abort the session; a real problem still does).
  double start_timeout_s = 0.1;
  // The joint sensors, for the telemetry's joint-sensor angles (present = false: none).
  JointSensorGeometry joint_sensors{};
  // The hold from the measured state to rest once the drives are on: its deceleration
  // (it lasts at least settle_s).
  double catch_deceleration_rad_s2 = 20.0;
  // The first stretch of the session over which start_step_rad() looks for a jump.
  double start_window_s = 1.0;
  // How the session ends once the exercise (or the hold) is over and the leg is at rest.
  EndSequenceSettings end{};
  // Keep cycling this long once the drives are off at a normal end, so the record (and the
  // plant's truth) shows what the leg does then (SessionOptions::observe_after_end_s).
  double observe_after_end_s = 0.0;
};

enum class LifecyclePhase : std::uint8_t {
  kStarting, kEnabling, kHolding, kRunning, kStopping, kDisabling, kDone, kFault, kRefused,
  kResting,   // the end sequence: moving slowly to the rest pose, then a settle there
  kLowering,  // the end sequence: the output ramped to zero, the drives braking, until standstill
};
const char* lifecycle_phase_name(LifecyclePhase p) noexcept;

// Tracking statistics accumulated in the cycle (no telemetry needed, so drops can't bias them).
struct TrackingStats {
  std::array<double, hal::kJointCount> sum_sq_error_rad2{};
  std::array<double, hal::kJointCount> max_abs_error_rad{};
  std::uint64_t samples = 0;  // cycles that counted (RUNNING and STOPPING)
  std::array<double, hal::kJointCount> peak_abs_current_A{};
  std::array<double, hal::kJointCount> max_abs_q_rad{};
};

class ControlCycle {
 public:
  // Non-real-time. All references must outlive the cycle; `exercise` may be null (hold only).
  ControlCycle(const CyclePlan& plan, JointEstimator& estimator, JointController& controller,
               Supervisor& supervisor, ReferenceSource* exercise) noexcept;

  // Real-time. One cycle at loop time `t_s` (since the session start), measured period
  // `dt_s`, with this cycle's feedback. Fills the command to write and the telemetry record.
  // consecutive_overruns / overruns_in_window: missed start times in a row and within the
  // overrun window, this cycle's late start included.
  void step(double t_s, hal::TimeNs now_ns, double dt_s, int consecutive_overruns, int overruns_in_window,
            const hal::Feedback& fb,
            hal::Command& cmd, TelemetryRecord& rec) noexcept;

  LifecyclePhase phase() const noexcept { return phase_; }
  bool done() const noexcept {
    return (phase_ == LifecyclePhase::kDone && last_t_s_ - phase_t0_s_ >= plan_.observe_after_end_s - 1e-9) ||
           phase_ == LifecyclePhase::kRefused ||
           (phase_ == LifecyclePhase::kFault && fault_epilogue_over_);
  }
  // An operator's stop (SIGINT/SIGTERM), taken at the next step(): the first ends the session
  // as its duration would (controlled stop, then disable: stop category 1), `immediate` powers
  // the drives off at once (category 0). Real-time: sets flags only.
  void request_operator_stop(bool immediate) noexcept {
    operator_stop_ = true;
    operator_power_off_ = operator_power_off_ || immediate;
  }
  // Whether an operator's stop ended (or is ending) the session, and whether at once.
  bool operator_stopped() const noexcept { return operator_stop_taken_; }
  bool operator_powered_off() const noexcept { return operator_power_off_taken_; }
  // Why the session did not end as planned (static text), or nullptr.
  const char* failure() const noexcept { return failure_; }
  // Phase kRefused at the start: what refused the enable (why == kNone otherwise).
  const EnableBlock& start_refusal() const noexcept { return start_refusal_; }
  const TrackingStats& tracking() const noexcept { return tracking_; }
  double run_started_s() const noexcept { return run_t0_s_; }
  // The joint state the controller ran on: the motor encoders', but for a joint whose motor
  // encoder the supervisor found failed, its joint sensor's (JointSensorEstimator).
  const JointState& state() const noexcept { return state_; }
  const Reference& reference() const noexcept { return ref_; }
  // The end sequence: when the drives were commanded off after it (< 0: not yet).
  double end_power_off_s() const noexcept { return end_off_s_; }
  const EndSequence& end_sequence() const noexcept { return end_; }
  // Largest |q_ref(k) - q_ref(k-1)| per joint over the cycles of the first start_window_s.
  const std::array<double, hal::kJointCount>& start_step_rad() const noexcept { return start_step_rad_; }

 private:
  void advance_lifecycle(double t_s, const SupervisorVerdict& v, const hal::Feedback& fb) noexcept;
  Reference hold_reference(double t_s) const noexcept;
  // The joints whose motor encoder failed take their joint sensor's angle and velocity.
  void run_on_joint_sensors(JointState& s) const noexcept;
  // From a hold at rest in ENABLED: the end sequence, or a disable when it is off.
  void begin_end(double t_s) noexcept;

  CyclePlan plan_;
  JointEstimator& estimator_;
  JointController& controller_;
  Supervisor& supervisor_;
  ReferenceSource* exercise_;

  LifecyclePhase phase_ = LifecyclePhase::kStarting;
  bool first_ = true;
  bool stop_requested_ = false;
  bool operator_stop_ = false;
  bool operator_power_off_ = false;
  bool operator_stop_taken_ = false;
  bool operator_power_off_taken_ = false;
  bool fault_epilogue_over_ = false;
  const char* failure_ = nullptr;
  EnableBlock start_refusal_{};
  double phase_t0_s_ = 0.0;
  double run_t0_s_ = -1.0;
  Vec3 hold_q_rad_ = Vec3::Zero();
  SoftStop catch_{};  // the hold from the drives' enable on: measured state -> rest
  double catch_t0_s_ = 0.0;
  bool caught_ = false;
  JointState state_{};
  JointSensorEstimator joint_sensor_state_{};
  Reference ref_{};
  TrackingStats tracking_{};
  std::array<double, hal::kJointCount> start_step_rad_{};
  Vec3 prev_ref_q_rad_ = Vec3::Zero();
  bool have_prev_ref_ = false;
  std::array<double, hal::kJointCount> joint_sensor_rad_{};  // last converted reading (NaN: none)
  EndSequence end_{};
  double end_off_s_ = -1.0;
  double last_t_s_ = 0.0;
};

}  // namespace llrr::firmware
