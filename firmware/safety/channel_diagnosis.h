#pragma once
// Which of a joint's two position measurements failed, from the data, on a board with joint
// sensors: the motor encoder (through the gearbox) and the joint-side sensor on the gearbox
// output. The supervisor holds a joint with power on the healthy channel when the data tell
// which one failed (firmware/safety/README.md, "Holding on the healthy channel"), and cuts it
// as before when they cannot.
//
// The physical argument: through a gearbox the two channels move together to within the
// backlash. A channel that stands (its raw reading within one count, a dither) while the
// other travels more than half the cross-check tolerance is the dead one: the joint cannot
// move that far with its motor shaft standing, nor the motor with the joint standing. A
// joint-sensor step larger than the joint can travel in one sample interval is the sensor's
// jump. Whatever else parted the channels (both moved, or they parted within one sample at a
// speed the joint can reach) is ambiguous: a small sensor jump, a frozen encoder at speed, a
// slipping gear or a miscounting encoder read alike.
// Real-time: fixed-size state, no allocation, noexcept. Header-only.
#include <cmath>
#include <cstdint>

namespace llrr::firmware {

enum class PositionChannel : std::uint8_t {
  kNone = 0,          // no failed channel known
  kMotorEncoder = 1,
  kJointSensor = 2,
};
const char* position_channel_name(PositionChannel c) noexcept;

// The diagnosis of a fault of codes 21/24/25, and why (FaultRecord::diagnosis).
enum class ChannelDiagnosis : std::uint8_t {
  kNotApplicable = 0,     // not a position-channel fault, or a board without joint sensors
  kMotorEncoderJump,      // 21: the motor counts stepped beyond any motion in one sample
  kMotorEncoderFrozen,    // 24: the motor counts stood while the joint sensor travelled
  kJointSensorStuck,      // 24: the joint sensor's reading stood while the motor travelled
  kJointSensorJump,       // 24: the joint sensor stepped beyond any motion in one sample
  kJointSensorLost,       // 25: flagged not-ok, or silent
  // Cut (category 0), the data cannot tell:
  kAmbiguousFastSplit,    // 24: the channels parted within one sample at a reachable speed
  kAmbiguousBothMoved,    // 24: neither channel stood (slip, miscount, drift)
  kOtherChannelInDoubt,   // the other channel was already in doubt (mismatch, lost, stale)
};
const char* channel_diagnosis_name(ChannelDiagnosis d) noexcept;
// The channel a diagnosis names as failed (kNone: ambiguous or not applicable).
PositionChannel channel_named(ChannelDiagnosis d) noexcept;

// What the cross-check saw at the joint-sensor sample that shows a mismatch (code 24).
struct MismatchEvidence {
  // The motor counts stayed within one count since `motor_still_since`; the joint sensor's
  // travel since then (rad).
  bool motor_still = false;
  double joint_sensor_travel_rad = 0.0;
  // The joint sensor's raw reading stayed within one count since it last moved; the
  // motor-derived travel since then (rad).
  bool joint_sensor_still = false;
  double motor_travel_rad = 0.0;
  // The last sample interval: each channel's step and the interval's length.
  double joint_sensor_step_rad = 0.0;
  double motor_step_rad = 0.0;
  double step_interval_s = 0.0;
  bool have_step = false;  // a previous ok sample exists
};

struct DiagnosisLimits {
  double tolerance_rad = 0.0;        // the cross-check's tolerance
  double plausible_speed_rad_s = 0;  // the fastest the joint can move (overspeed bound)
  double resolution_rad = 0.0;       // one count of the joint sensor
};

// The rules, in order (README, "Holding on the healthy channel"):
//   1. the joint sensor's own step beyond plausible_speed * interval + tolerance / 2 + 2 counts:
//      its jump;
//   2. the channels parted by more than tolerance / 2 within that one interval at a reachable
//      speed: ambiguous;
//   3. the motor counts stood while the joint sensor travelled more than tolerance / 2: the
//      motor encoder is frozen;
//   4. the joint sensor stood while the motor travelled more than tolerance / 2: it is stuck;
//   5. otherwise ambiguous.
inline ChannelDiagnosis diagnose_mismatch(const MismatchEvidence& e, const DiagnosisLimits& l) noexcept {
  const double half = 0.5 * l.tolerance_rad;
  if (e.have_step) {
    const double bound = l.plausible_speed_rad_s * e.step_interval_s + half + 2.0 * l.resolution_rad;
    if (!(std::fabs(e.joint_sensor_step_rad) <= bound)) return ChannelDiagnosis::kJointSensorJump;
    if (!(std::fabs(e.joint_sensor_step_rad - e.motor_step_rad) <= half)) return ChannelDiagnosis::kAmbiguousFastSplit;
  }
  if (e.motor_still && !e.joint_sensor_still && std::fabs(e.joint_sensor_travel_rad) > half) {
    return ChannelDiagnosis::kMotorEncoderFrozen;
  }
  if (e.joint_sensor_still && !e.motor_still && std::fabs(e.motor_travel_rad) > half) {
    return ChannelDiagnosis::kJointSensorStuck;
  }
  return ChannelDiagnosis::kAmbiguousBothMoved;
}

// Keeps, per joint, the evidence above from the fresh ok joint-sensor samples: where each
// channel last moved, and the last sample's values. Fed by the supervisor at every such
// sample, with the motor's raw counts and its derived angle at the sample's instant.
class ChannelEvidence {
 public:
  void reset() noexcept { *this = ChannelEvidence{}; }

  // js_rad: the sample's angle; js_count_rad: one count of the sensor (its reading stands
  // while within one count of where it last moved); motor_counts: the drive's raw counts;
  // motor_rad: the motor-derived angle at the sample's instant; t_s: the sample's time.
  void sample(double js_rad, double js_count_rad, std::int32_t motor_counts, double motor_rad, double t_s) noexcept {
    if (!have_) {
      have_ = true;
      anchor_counts_ = motor_counts;
      js_at_motor_anchor_ = js_rad;
      anchor_js_ = js_rad;
      motor_at_js_anchor_ = motor_rad;
      e_ = MismatchEvidence{};
    } else {
      e_.have_step = true;
      e_.joint_sensor_step_rad = js_rad - prev_js_;
      e_.motor_step_rad = motor_rad - prev_motor_;
      e_.step_interval_s = t_s - prev_t_s_;
    }
    // Modular on the int32 circle: the counts wrap.
    const auto dc = static_cast<std::int32_t>(static_cast<std::uint32_t>(motor_counts) -
                                              static_cast<std::uint32_t>(anchor_counts_));
    const bool motor_moved = dc > 1 || dc < -1;
    if (motor_moved) {
      anchor_counts_ = motor_counts;
      js_at_motor_anchor_ = js_rad;
    }
    const bool js_moved = !(std::fabs(js_rad - anchor_js_) <= 1.5 * js_count_rad);
    if (js_moved) {
      anchor_js_ = js_rad;
      motor_at_js_anchor_ = motor_rad;
    }
    // Still: within the band of its anchor at this sample and at least the one before.
    since_motor_moved_ = motor_moved ? 0 : since_motor_moved_ + 1;
    since_js_moved_ = js_moved ? 0 : since_js_moved_ + 1;
    e_.motor_still = since_motor_moved_ > 0;
    e_.joint_sensor_still = since_js_moved_ > 0;
    e_.joint_sensor_travel_rad = js_rad - js_at_motor_anchor_;
    e_.motor_travel_rad = motor_rad - motor_at_js_anchor_;
    prev_js_ = js_rad;
    prev_motor_ = motor_rad;
    prev_t_s_ = t_s;
  }

  const MismatchEvidence& evidence() const noexcept { return e_; }
  bool have() const noexcept { return have_; }

 private:
  bool have_ = false;
  std::int32_t anchor_counts_ = 0;
  double js_at_motor_anchor_ = 0.0;
  double anchor_js_ = 0.0;
  double motor_at_js_anchor_ = 0.0;
  std::uint32_t since_motor_moved_ = 0;
  std::uint32_t since_js_moved_ = 0;
  double prev_js_ = 0.0, prev_motor_ = 0.0, prev_t_s_ = 0.0;
  MismatchEvidence e_{};
};

inline const char* position_channel_name(PositionChannel c) noexcept {
  switch (c) {
    case PositionChannel::kNone: return "none";
    case PositionChannel::kMotorEncoder: return "motor-encoder";
    case PositionChannel::kJointSensor: return "joint-sensor";
  }
  return "unknown";
}

inline const char* channel_diagnosis_name(ChannelDiagnosis d) noexcept {
  switch (d) {
    case ChannelDiagnosis::kNotApplicable: return "not-applicable";
    case ChannelDiagnosis::kMotorEncoderJump: return "motor-encoder-jump";
    case ChannelDiagnosis::kMotorEncoderFrozen: return "motor-encoder-frozen";
    case ChannelDiagnosis::kJointSensorStuck: return "joint-sensor-stuck";
    case ChannelDiagnosis::kJointSensorJump: return "joint-sensor-jump";
    case ChannelDiagnosis::kJointSensorLost: return "joint-sensor-lost";
    case ChannelDiagnosis::kAmbiguousFastSplit: return "ambiguous-fast-split";
    case ChannelDiagnosis::kAmbiguousBothMoved: return "ambiguous-both-moved";
    case ChannelDiagnosis::kOtherChannelInDoubt: return "other-channel-in-doubt";
  }
  return "unknown";
}

inline PositionChannel channel_named(ChannelDiagnosis d) noexcept {
  switch (d) {
    case ChannelDiagnosis::kMotorEncoderJump:
    case ChannelDiagnosis::kMotorEncoderFrozen:
      return PositionChannel::kMotorEncoder;
    case ChannelDiagnosis::kJointSensorStuck:
    case ChannelDiagnosis::kJointSensorJump:
    case ChannelDiagnosis::kJointSensorLost:
      return PositionChannel::kJointSensor;
    default:
      return PositionChannel::kNone;
  }
}

}  // namespace llrr::firmware
