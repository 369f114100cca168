#pragma once
// The end of a session (firmware/safety/README.md, "Ending a session"): from the hold the
// exercise's stop ended in, a slow minimum-jerk move of every joint to the rest pose, a
// settle there, then the lowering: the controller's output ramped linearly to zero while the
// drives stay enabled (zero duty on an enabled bridge shorts the windings: the same dynamic
// braking a disabled drive gives), until every joint has stood still for a while. Only then
// may the drives be disabled: the leg is already carried by friction, the patient's tissue or
// a support, and disabling changes nothing it feels. A raised limb is never let go from a hold.
// Real-time: begin(), reference(), output_scale() and update() never allocate, lock or throw.
#include <array>

#include "firmware/control/control_types.h"
#include "firmware/trajectory/quintic.h"
#include "hal/types.h"

namespace llrr::firmware {

struct EndSequenceSettings {
  // false: disable straight from the hold (not a board key; only for tests that show what the
  // end sequence prevents).
  bool enabled = true;
  Vec3 rest_pose_rad = Vec3::Zero();  // model angles, inside the soft limits (checked on load)
  double speed_rad_s = 0.17453292519943295;  // 10 deg/s: the rest move's mean speed, per joint
  // Hold where the stop ended this long before the rest move: a compliant controller's way to
  // full guidance (the impedance controller's ramp), so the move is led, not left to the leg.
  double lead_in_s = 0.0;
  double settle_s = 0.3;       // hold at the rest pose before the lowering
  double lower_time_s = 1.0;   // the holding torque's ramp to zero
  // At zero output the drives stay enabled (braking) until every joint's estimated speed has
  // been below standstill_speed_rad_s for standstill_s, at most standstill_timeout_s after
  // the ramp; then they are disabled either way (the limb is braked the same).
  double standstill_speed_rad_s = 0.01;
  double standstill_s = 0.3;
  double standstill_timeout_s = 3.0;
};

// The longest the sequence can take from any hold inside [lo, hi] (per joint): the rest move
// across the whole range, the settle, the ramp and the standstill timeout. For time caps.
double end_sequence_bound_s(const EndSequenceSettings& s, const Vec3& lo_rad, const Vec3& hi_rad) noexcept;

class EndSequence {
 public:
  enum class Stage { kIdle, kResting, kLowering, kReleased };

  void configure(const EndSequenceSettings& s) noexcept { s_ = s; }
  const EndSequenceSettings& settings() const noexcept { return s_; }
  // From the hold at `from_q_rad` (at rest), at time t_s: every joint arrives at the rest pose
  // together, at the mean speed of the joint with the longest way.
  void begin(double t_s, const Vec3& from_q_rad) noexcept;
  Stage stage() const noexcept { return stage_; }
  bool active() const noexcept { return stage_ == Stage::kResting || stage_ == Stage::kLowering; }
  double rest_move_s() const noexcept { return move_s_; }
  // The reference while active (the rest move, then the rest pose at rest).
  Reference reference(double t_s) const noexcept;
  // The factor on the controller's output: 1 until the lowering, then a ramp to 0.
  double output_scale(double t_s) const noexcept;
  // Advances the stages with this cycle's estimated joint speeds; true once the drives may be
  // disabled (kReleased), from then on.
  bool update(double t_s, const Vec3& qd_rad_s) noexcept;
  double lowering_started_s() const noexcept { return lower_t0_s_; }

 private:
  EndSequenceSettings s_{};
  Stage stage_ = Stage::kIdle;
  std::array<Quintic, hal::kJointCount> move_{};
  double move_s_ = 0.0;
  double t0_s_ = 0.0;
  double lower_t0_s_ = -1.0;
  double still_since_s_ = -1.0;
};

}  // namespace llrr::firmware
