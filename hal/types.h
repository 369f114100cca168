#pragma once
// Plain data exchanged across the HAL boundary, once per cycle. Joint order: hip, knee, ankle.
// No OS or bus headers here: backends translate to and from these.
#include <array>
#include <cstddef>
#include <cstdint>

namespace llrr::hal {

inline constexpr std::size_t kJointCount = 3;
enum class Joint : std::uint8_t { kHip = 0, kKnee = 1, kAnkle = 2 };
inline constexpr std::array<const char*, kJointCount> kJointNames{"hip", "knee", "ankle"};

using TimeNs = std::int64_t;  // monotonic nanoseconds

// Drive status bits reported by each drive (and by the plant backend the same way).
namespace status {
inline constexpr std::uint16_t kReady = 1u << 0;      // powered, configured, may be enabled
inline constexpr std::uint16_t kEnabled = 1u << 1;    // bridge enabled, follows duty
inline constexpr std::uint16_t kFault = 1u << 2;      // see fault bits
// The drive's safe-torque-off input is open (e-stop pressed or safety chain broken): the
// bridge is forced off by hardware whatever the controller commands.
inline constexpr std::uint16_t kSafeTorqueOff = 1u << 3;
// Motor power (the DC link) is present. Logic power alone keeps the drive answering with
// this bit clear; the e-stop cuts motor power, so it normally clears together with kReady.
inline constexpr std::uint16_t kMotorPower = 1u << 4;
}  // namespace status
// Drive enable is a polled state machine: the controller holds JointCommand::enable and
// watches these bits, one read per cycle. A drive goes kReady -> (enable held for its
// enable delay) -> kReady|kEnabled; a fault drops kEnabled and sets kFault until the enable
// request is released and raised again. Releasing enable disables the bridge at once.

// Drive fault bits (sticky in the drive until it is disabled and re-enabled).
namespace drive_fault {
inline constexpr std::uint16_t kOvercurrent = 1u << 0;
inline constexpr std::uint16_t kOvertemperature = 1u << 1;
inline constexpr std::uint16_t kUndervoltage = 1u << 2;
inline constexpr std::uint16_t kOvervoltage = 1u << 3;
inline constexpr std::uint16_t kEncoder = 1u << 4;
inline constexpr std::uint16_t kCommandTimeout = 1u << 5;
inline constexpr std::uint16_t kInternal = 1u << 6;
}  // namespace drive_fault

struct JointFeedback {
  // Motor-side quadrature counts, wraps as int32 (a consumer must difference them modulo 2^32).
  std::int32_t encoder_counts = 0;
  float current_A = 0.0f;           // motor current, signed
  std::uint16_t status = 0;         // status::*
  std::uint16_t faults = 0;         // drive_fault::*
  TimeNs sample_time_ns = 0;        // when the drive sampled encoder and current
  bool fresh = false;               // a new sample arrived since the previous read()

  // Joint-side absolute position sensor (on the gearbox output), raw as the sensor gives
  // it: 0 .. 2^bits - 1 per joint revolution. Its geometry (bits, zero offset, direction)
  // is the board's; the firmware converts. It updates more slowly than the motor encoder
  // (PROTOCOL.md), so it has its own freshness and sample time.
  std::uint16_t joint_sensor_raw = 0;
  bool joint_sensor_ok = false;         // the sensor reports a valid reading (magnet in range)
  bool joint_sensor_fresh = false;      // a new joint-sensor sample arrived since the previous read()
  TimeNs joint_sensor_time_ns = 0;      // when the drive sampled the joint sensor
};

struct Feedback {
  std::array<JointFeedback, kJointCount> joints{};
  bool estop_pressed = false;  // the e-stop input, as wired to the controller
  // Bus / transport events since the last read that are advisories, never faults on their
  // own (error-warning/passive transitions, protocol errors, lost or dropped frames, frames
  // in a format the protocol does not use): counted, shown, judged by their effect (missing
  // answers are the feedback timeout).
  std::uint32_t link_errors = 0;
  // Bus conditions that are faults by themselves (link_fault::*), present while they last.
  std::uint8_t link_faults = 0;
};

namespace link_fault {
// The controller's CAN interface is bus-off: nothing it sends reaches a drive.
inline constexpr std::uint8_t kBusOff = 1u << 0;
// Frames go unacknowledged while no drive answers: no drive on the bus (cable, power).
inline constexpr std::uint8_t kNoAck = 1u << 1;
// The transport itself failed (a send or receive error other than a full queue: interface
// down, socket closed).
inline constexpr std::uint8_t kTransport = 1u << 2;
}  // namespace link_fault

struct JointCommand {
  float duty = 0.0f;    // PWM duty in [-1, 1]; motor voltage = duty * supply. Ignored when disabled.
  bool enable = false;  // request bridge enabled (hold it true every cycle to stay enabled)
};

struct Command {
  std::array<JointCommand, kJointCount> joints{};
};

// Small status codes in the ArduPilot manner: negative error, 0 nothing to do, 1 done.
enum class IoStatus : std::int8_t { kError = -1, kNoData = 0, kOk = 1 };

}  // namespace llrr::hal
