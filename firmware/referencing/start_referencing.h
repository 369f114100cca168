#pragma once
// How a session learns where the joints are before anything is enabled (firmware/README.md,
// "Referencing"), by the board's means:
//   joint-sensor  the board has joint_sensors: poll the drives at the loop's rate until every
//                 joint has reported a fresh, ok joint-sensor sample (JointSensorReferencer),
//                 at most joint_sensors.reference_timeout_ms; then the motor encoders' zero
//                 offsets make the motor-derived angles equal the joint sensors'.
//   absolute      encoders.absolute: the board's zero_offset_counts hold from power-up.
//   homing        neither: with `home` (--home, a commissioning board with a
//                 homing: section) every joint is homed against its end stop
//                 (firmware/referencing/homing.h), at the loop's rate with the drives on;
//                 without, the session is refused.
// Non-real-time (it builds the refusal text); the polling and the homing cycles allocate nothing.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/referencing/homing.h"
#include "firmware/referencing/joint_sensor_geometry.h"
#include "hal/clock.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

struct ReferencingOutcome {
  std::string method;  // joint-sensor | absolute | homing
  bool ok = false;
  double t_s = 0.0;    // from the first read to the referencing
  std::string why;     // the refusal (or the homing failure) when !ok
  bool moved = false;  // homing enabled the drives: a failure is a fault, not a refusal
  std::string failure;  // homing: the failure's name (homing-travel-limit, ...), empty if none
  int failure_joint = -1;
  std::array<double, hal::kJointCount> contact_current_A{};  // homing: at each joint's contact
  std::array<std::int32_t, hal::kJointCount> zero_offset_counts{};  // for EstimatorConfig
  hal::Feedback last{};  // the last feedback read (the pose is planned from it)
  hal::TimeNs first_read_ns = 0;
};

// The board's joint sensors as the referencer and the cross-check read them (present = false
// when the board has none). The conversion window is centred on each joint's hard range.
JointSensorGeometry joint_sensor_geometry(const BoardConfig& board);

// The homing run's plan from a board with a homing: section: that section, the drives of its
// robot description, its limits and loop.
HomingPlan homing_plan(const BoardConfig& board);

// Why --home cannot apply to this board (joint sensors, absolute encoders, a patient
// attached, no homing: section), or why the board cannot start without it; nothing if fine.
std::optional<std::string> homing_refusal(const BoardConfig& board, bool home);

// Reads the drives (drives disabled) until referenced or refused; homes first when the board
// needs it and `home` is set. The backend must be started.
// `stop_signals` (may be null): the operator's stops so far; one ends homing at once.
ReferencingOutcome reference_joints(const BoardConfig& board, hal::RobotHardware& hardware, hal::Clock& clock,
                                    bool home = false, const std::atomic<int>* stop_signals = nullptr);

}  // namespace llrr::firmware
