#pragma once
// End-stop homing of incremental motor encoders (a board without joint sensors, with no
// patient attached): each joint in turn is moved slowly into the mechanical stop the board
// names until the current pushing into it holds above a threshold with the joint stopped,
// then backed off; its zero offset is set so that the motor-derived angle at contact equals
// the stop's angle. firmware/README.md, "Referencing", has the procedure and its figures.
//
// Nothing here knows the absolute pose (that is what homing finds), so everything works in
// encoder-relative angles (the board's zero offsets, wherever they put the joint) and the
// control law needs no model of gravity: per joint a PID on the relative angle, its output a
// joint torque capped at the board's current_cap_A, turned into a voltage by the drive model
// (R i + Ke Kg qd). The integral carries gravity and friction as whatever load they are; the
// cap bounds what the drive can push into a stop, an obstacle or a person.
//
// Order: ankle, knee, hip (distal first), for gravity. A joint's load on its way into the stop
// is the gravity of the links it carries, which depends on their angles; homed distal first,
// the hip, which carries the most (the whole leg), homes last with the knee and ankle parked
// at known angles (their back-off positions), so its load at its stop is a known figure the
// threshold is set above; the knee and the ankle carry little (the shank and foot: a few N m
// at their stops whatever the hip's unknown angle), so homing them with the pose above
// unknown costs little. Proximal first would leave the hip's load depending on the unknown
// knee flexion (on the sim board from 9 to 14 N m at its stop).
//
// Real-time: HomingCycle::step() never allocates, locks, blocks or throws.
#include <array>
#include <cstdint>

#include "firmware/control/control_types.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/referencing/homing_config.h"
#include "hal/types.h"

namespace llrr::firmware {

// What ended a homing run early. Every one disables the drives at once and is latched.
enum class HomingFailure : std::uint8_t {
  kNone = 0,
  kTravelLimit,    // a joint moved travel_max_deg from where homing found it: no stop there
  kTimeout,        // a joint's homing took longer than its timeout_s
  kBlocked,        // the joint could not move away from its stop's side, or met resistance
                   // before it had moved back to where it started the approach
  kOvercurrent,    // measured |current| above the joint's limits.current_max_A
  kOverspeed,      // |velocity| above the joint's homing velocity_max_deg_s
  kDriveFault,     // a drive reports a fault, or dropped its enable
  kEnableTimeout,  // the drives did not report enabled within limits.enable_timeout_ms
  kStaleFeedback,  // no fresh sample for limits.stale_timeout_ms
  kEstop,
  kOverruns,       // loop.max_consecutive_overruns in a row
  kNonFinite,      // a non-finite measurement or command
  kOperatorStop,   // the operator stopped the session (SIGINT/SIGTERM): released at once
};
// "homing-travel-limit", "homing-timeout", ... (stable names: summary.json and messages).
const char* homing_failure_name(HomingFailure f) noexcept;

struct HomingPlan {
  std::array<HomingJointConfig, 3> joints{};
  std::array<std::size_t, 3> order{2, 1, 0};  // ankle, knee, hip
  double period_s = 0.001;
  double supply_V = 24.0;
  std::array<int, 3> direction{1, 1, 1};  // drive mounting (duty = dir * U / supply)
  Vec3 resistance_Ohm = Vec3::Zero();
  Vec3 back_emf_V_s_rad = Vec3::Zero();   // Ke Kg: V per rad/s of the joint
  Vec3 torque_per_amp_Nm_A = Vec3::Zero();  // Kt Kg
  Vec3 inertia_kg_m2 = Vec3::Zero();      // the largest the joint sees (for its damping)
  std::array<double, 3> current_limit_A{};  // the board's limits.current_max_A
  hal::TimeNs enable_timeout_ns = 200'000'000;
  hal::TimeNs stale_timeout_ns = 3'000'000;
  int max_consecutive_overruns = 5;
  EstimatorConfig estimator{};  // with the board's zero offsets: "relative" angles
};

// The distance each joint first moves away from its stop (so a joint already resting on it
// is found, and one that cannot move is blocked), and the lead of the reference at which the
// position gain alone asks for the cap (how far it can wind into a stop).
inline constexpr double kHomingClearRad = 2.0 * 0.017453292519943295;
inline constexpr double kHomingLeadRad = 1.0 * 0.017453292519943295;
// After the back-off each joint holds this long before the next one starts.
inline constexpr double kHomingSettleS = 0.3;

class HomingCycle {
 public:
  enum class Phase : std::uint8_t { kEnabling, kHoming, kDisabling, kDone, kFailed };
  enum class Stage : std::uint8_t { kClear, kApproach, kBackoff, kSettle };

  // Non-real-time.
  explicit HomingCycle(const HomingPlan& plan) noexcept;

  // Real-time. One cycle at time now_ns with this cycle's feedback; fills the command.
  void step(hal::TimeNs now_ns, double dt_s, int consecutive_overruns, const hal::Feedback& fb,
            hal::Command& cmd) noexcept;

  // Real-time: the operator's stop; the next step() releases every drive.
  void request_operator_stop() noexcept { stop_requested_ = true; }

  Phase phase() const noexcept { return phase_; }
  bool done() const noexcept { return phase_ == Phase::kDone || phase_ == Phase::kFailed; }
  bool moved() const noexcept { return enabled_once_; }  // the drives were enabled
  HomingFailure failure() const noexcept { return failure_; }
  int failure_joint() const noexcept { return failure_joint_; }
  double failure_value() const noexcept { return failure_value_; }  // SI: the measurement
  hal::TimeNs failure_ns() const noexcept { return failure_ns_; }
  // Valid once done() without failure: the encoders' zero offsets for the estimator.
  const std::array<std::int32_t, 3>& zero_offset_counts() const noexcept { return zero_; }
  // Per joint: when its contact was taken and how hard it pushed then (measured current).
  const std::array<hal::TimeNs, 3>& contact_ns() const noexcept { return contact_ns_; }
  const std::array<double, 3>& contact_current_A() const noexcept { return contact_current_A_; }

 private:
  void fail(HomingFailure f, int joint, double value, hal::TimeNs now_ns) noexcept;
  bool protections(hal::TimeNs now_ns, int consecutive_overruns, const hal::Feedback& fb) noexcept;
  void advance_joint(hal::TimeNs now_ns, double dt_s) noexcept;
  void control(double dt_s, hal::Command& cmd) noexcept;
  void start_joint(hal::TimeNs now_ns) noexcept;

  HomingPlan plan_;
  JointEstimator estimator_;
  JointState state_{};
  Phase phase_ = Phase::kEnabling;
  bool first_ = true;
  bool enabled_once_ = false;
  bool stop_requested_ = false;
  hal::TimeNs phase_t0_ns_ = 0;
  std::size_t step_ = 0;  // index into plan_.order
  Stage stage_ = Stage::kClear;
  hal::TimeNs joint_t0_ns_ = 0;
  hal::TimeNs stage_t0_ns_ = 0;
  hal::TimeNs contact_since_ns_ = -1;
  double target_rad_ = 0.0;          // of the active stage, relative
  double approach_start_rad_ = 0.0;
  double contact_rad_ = 0.0;
  Vec3 q_ref_ = Vec3::Zero();
  Vec3 qd_ref_ = Vec3::Zero();
  Vec3 integral_Nm_ = Vec3::Zero();
  Vec3 free_integral_Nm_ = Vec3::Zero();  // the last integral of free motion: the load
  Vec3 q_start_ = Vec3::Zero();           // where homing found each joint
  Vec3 kp_ = Vec3::Zero(), kd_ = Vec3::Zero(), ki_ = Vec3::Zero(), cap_Nm_ = Vec3::Zero();
  std::array<hal::TimeNs, 3> last_fresh_ns_{};
  std::array<std::int32_t, 3> counts_{};  // this cycle's
  std::array<std::int32_t, 3> zero_{};
  std::array<hal::TimeNs, 3> contact_ns_{};
  std::array<double, 3> contact_current_A_{};
  HomingFailure failure_ = HomingFailure::kNone;
  int failure_joint_ = -1;
  double failure_value_ = 0.0;
  hal::TimeNs failure_ns_ = 0;
};

}  // namespace llrr::firmware
