#pragma once
// Stable fault codes: the numbers are part of the telemetry and summary.json interface.
// Never renumber; add new codes at the end of their group. The reaction of every code, its
// detection rule and latency are tabulated in firmware/safety/README.md.
#include <cstdint>

#include "firmware/safety/channel_diagnosis.h"

namespace llrr::firmware {

enum class FaultCode : std::uint16_t {
  kNone = 0,
  // Position / motion limits
  kSoftLimit = 10,        // soft position limit crossed: controlled stop
  kHardLimit = 11,        // hard position limit crossed: immediate disable
  kVelocityLimit = 12,
  kTrackingError = 13,    // |q_ref - q| too large (patient resisting, spasticity): controlled stop
  kHardLimitPredicted = 14,  // a cut now would coast past the hard limit: stop with power, hold
  kOverspeed = 15,        // |qd| far above the velocity limit (a runaway): immediate disable
  // A joint holding with power after a fault (stop category 2, or the others of a joint-scope
  // cut) moved more than standstill_window_rad from where its hold began: that joint is cut.
  kHoldMotion = 16,
  // A joint holding with power was moved out of its standstill window *against* its drive
  // (the drive's torque opposes the displacement): a patient or a load beyond the torque caps
  // overpowers the hold. The joint keeps being held; cutting would remove its only resistance.
  kHoldOverpowered = 17,
  // Sensors
  kOvercurrent = 20,      // measured motor current above the limit
  kEncoderJump = 21,      // implausible step between two samples
  kEncoderFrozen = 22,    // counts unchanged while the joint should be moving
  kStaleFeedback = 23,    // no fresh sample for too long
  // Motor-derived angle and joint sensor disagree beyond the board's tolerance: gear slip,
  // a motor-encoder failure (frozen, miscounting) or a joint-sensor failure (stuck, jumped).
  kJointSensorMismatch = 24,
  kJointSensorLost = 25,  // the joint sensor reports not-ok, or no fresh sample for too long
  // Drives and bus
  kDriveFault = 30,       // drive reported a fault bit
  kDriveEnableTimeout = 31,
  kBusError = 32,         // the transport failed: a send or receive error (interface down...)
  kWindingTemperature = 33,  // estimated winding temperature (from measured current) at its limit
  kBusOff = 34,           // the controller's CAN interface went bus-off: no frame reaches a drive
  kNoDriveOnBus = 35,     // frames unacknowledged (CAN no-ACK) while no drive answers
  // A drive reports enabled although its enable bit has been low for longer than
  // enable_timeout: re-checked every cycle for as long as it lasts.
  kDriveNotDisabled = 36,
  // Execution
  kOverruns = 40,         // N consecutive cycle overruns
  kNonFiniteOutput = 41,  // controller produced NaN/Inf: zero voltage instead
  // Operator
  kEstop = 50,
};

// What the supervisor does about a fault.
enum class FaultReaction : std::uint8_t {
  kControlledStop = 0,    // decelerate along a soft-stop reference, then disable
  kImmediateDisable = 1,  // zero duty and disable now
};

// Stop categories after IEC 60204-1, as the supervisor applies them (firmware/safety/README.md):
//   k0: power off at once (the disabled bridges short the windings: dynamic braking);
//   k1: a controlled stop with power, then power off;
//   k2: a controlled stop, then hold with power under standstill monitoring (kHoldMotion).
enum class StopCategory : std::uint8_t { k0 = 0, k1 = 1, k2 = 2 };
// Which joints a reaction removes power from: every joint, or only the joint whose check
// raised it, the others being brought to rest and held (a category-2 stop) because their own
// measurements and drives are independent of the fault.
enum class FaultScope : std::uint8_t { kAllJoints = 0, kFaultyJoint = 1 };

// Every code but kNone, in numeric order (for tables, telemetry headers and tests).
inline constexpr FaultCode kAllFaultCodes[] = {
    FaultCode::kSoftLimit,      FaultCode::kHardLimit,          FaultCode::kVelocityLimit,
    FaultCode::kTrackingError,  FaultCode::kHardLimitPredicted, FaultCode::kOverspeed,
    FaultCode::kHoldMotion,     FaultCode::kHoldOverpowered,
    FaultCode::kOvercurrent,    FaultCode::kEncoderJump,        FaultCode::kEncoderFrozen,
    FaultCode::kStaleFeedback,  FaultCode::kJointSensorMismatch, FaultCode::kJointSensorLost,
    FaultCode::kDriveFault,     FaultCode::kDriveEnableTimeout, FaultCode::kBusError,
    FaultCode::kWindingTemperature, FaultCode::kBusOff,         FaultCode::kNoDriveOnBus,
    FaultCode::kDriveNotDisabled,
    FaultCode::kOverruns,       FaultCode::kNonFiniteOutput,
    FaultCode::kEstop,
};

// "soft-limit", "encoder-jump"...; "none" for kNone, "unknown" for a number not listed.
const char* fault_name(FaultCode code) noexcept;
// The one reaction of each code (kImmediateDisable for unknown numbers: the safe default):
// kImmediateDisable for category 0, kControlledStop for categories 1 and 2.
FaultReaction fault_reaction(FaultCode code) noexcept;
// The stop category of each code (k0 for unknown numbers).
StopCategory stop_category(FaultCode code) noexcept;
// On a board with joint sensors, a fault of one of a joint's two position measurements
// (21 encoder-jump, 24 joint-sensor-mismatch, 25 joint-sensor-lost) whose failed channel the
// data name (channel_diagnosis.h): k2 in the faulty joint, a controlled stop from the measured
// state and a hold on the healthy channel. Every other code, and failed == kNone (the data
// cannot tell, or no second channel): stop_category(code).
StopCategory stop_category(FaultCode code, PositionChannel failed) noexcept;
// The scope of each code (kAllJoints for unknown numbers). A joint-scope code recorded
// without a joint (joint -1) acts on all joints.
FaultScope fault_scope(FaultCode code) noexcept;
// Stable telemetry bit of each code (one bit per code, never reused); 0 for kNone/unknown.
constexpr std::uint32_t fault_bit(FaultCode code) noexcept {
  // Bit positions are telemetry: fixed here, never derived from the enum order.
  switch (code) {
    case FaultCode::kNone: return 0;
    case FaultCode::kSoftLimit: return 1u << 0;
    case FaultCode::kHardLimit: return 1u << 1;
    case FaultCode::kVelocityLimit: return 1u << 2;
    case FaultCode::kTrackingError: return 1u << 3;
    case FaultCode::kHardLimitPredicted: return 1u << 4;
    case FaultCode::kOverspeed: return 1u << 5;
    case FaultCode::kHoldMotion: return 1u << 6;
    case FaultCode::kHoldOverpowered: return 1u << 7;
    case FaultCode::kOvercurrent: return 1u << 8;
    case FaultCode::kEncoderJump: return 1u << 9;
    case FaultCode::kEncoderFrozen: return 1u << 10;
    case FaultCode::kStaleFeedback: return 1u << 11;
    case FaultCode::kJointSensorMismatch: return 1u << 12;
    case FaultCode::kJointSensorLost: return 1u << 13;
    case FaultCode::kDriveFault: return 1u << 16;
    case FaultCode::kDriveEnableTimeout: return 1u << 17;
    case FaultCode::kBusError: return 1u << 18;
    case FaultCode::kWindingTemperature: return 1u << 19;
    case FaultCode::kBusOff: return 1u << 20;
    case FaultCode::kNoDriveOnBus: return 1u << 21;
    case FaultCode::kDriveNotDisabled: return 1u << 22;
    case FaultCode::kOverruns: return 1u << 24;
    case FaultCode::kNonFiniteOutput: return 1u << 25;
    case FaultCode::kEstop: return 1u << 28;
  }
  return 0;
}

}  // namespace llrr::firmware
