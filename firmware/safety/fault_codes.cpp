#include "firmware/safety/fault_codes.h"

namespace llrr::firmware {

const char* fault_name(FaultCode code) noexcept {
  switch (code) {
    case FaultCode::kNone: return "none";
    case FaultCode::kSoftLimit: return "soft-limit";
    case FaultCode::kHardLimit: return "hard-limit";
    case FaultCode::kVelocityLimit: return "velocity-limit";
    case FaultCode::kTrackingError: return "tracking-error";
    case FaultCode::kHardLimitPredicted: return "hard-limit-predicted";
    case FaultCode::kOverspeed: return "overspeed";
    case FaultCode::kHoldMotion: return "hold-motion";
    case FaultCode::kHoldOverpowered: return "hold-overpowered";
    case FaultCode::kOvercurrent: return "overcurrent";
    case FaultCode::kEncoderJump: return "encoder-jump";
    case FaultCode::kEncoderFrozen: return "encoder-frozen";
    case FaultCode::kStaleFeedback: return "stale-feedback";
    case FaultCode::kJointSensorMismatch: return "joint-sensor-mismatch";
    case FaultCode::kJointSensorLost: return "joint-sensor-lost";
    case FaultCode::kDriveFault: return "drive-fault";
    case FaultCode::kDriveEnableTimeout: return "drive-enable-timeout";
    case FaultCode::kBusError: return "bus-error";
    case FaultCode::kWindingTemperature: return "winding-temperature";
    case FaultCode::kBusOff: return "bus-off";
    case FaultCode::kNoDriveOnBus: return "no-drive-on-bus";
    case FaultCode::kDriveNotDisabled: return "drive-not-disabled";
    case FaultCode::kOverruns: return "overruns";
    case FaultCode::kNonFiniteOutput: return "non-finite-output";
    case FaultCode::kEstop: return "estop";
  }
  return "unknown";
}

StopCategory stop_category(FaultCode code) noexcept {
  switch (code) {
    // The position is trustworthy and the drives follow: bring the limb to rest with power
    // and keep holding it there (within the controller's torque caps) rather than hand it to
    // gravity. The standstill monitor cuts a held joint that moves anyway (kHoldMotion).
    // Tracking error: the patient resists the reference; the stop comes to rest from the
    // measured state and the hold does not push them back, it only keeps the limb from sinking.
    case FaultCode::kSoftLimit:
    case FaultCode::kVelocityLimit:
    case FaultCode::kTrackingError:
    // Moved out of its hold against its drive: the cause is outside the robot (a patient's
    // push, a load beyond the torque caps), and the drive is what still resists it.
    case FaultCode::kHoldOverpowered:
      return StopCategory::k2;
    // A predicted hard-limit crossing: a cut now would coast past the limit (the prediction
    // includes the cut's braking and gravity), so cutting is what would produce the breach.
    // Position and drive are trusted: brake with power from the measured state (the stop is
    // planned to end inside the hard limit) and hold there under the standstill monitor.
    case FaultCode::kHardLimitPredicted:
      return StopCategory::k2;
    // The winding is still below its limit when the estimate trips (the board's margin): the
    // stop costs a fraction of a second of current against a 600 s time constant, but a hold
    // would go on heating it, so the hot joint's drive goes off after the stop.
    case FaultCode::kWindingTemperature:
      return StopCategory::k1;
    // Bus-off, no drive on the bus, a failed transport: no command reaches the drives, so a
    // controlled stop cannot be carried out whatever is chosen here. What holds the leg is
    // the drives' own command timeout (5 ms) into dynamic braking (PROTOCOL.md "Bridge off
    // means dynamic braking"); commanding disable states the same intent, so that nothing
    // re-enables when the bus comes back.
    default:
      return StopCategory::k0;
  }
}

StopCategory stop_category(FaultCode code, PositionChannel failed) noexcept {
  // The data named the failed channel and the other one still measures the joint: hold it
  // with power on that one (the controlled stop comes to rest from the measured state, the
  // reference's own may be the failed channel's). Which code reported it does not matter.
  const bool position_channel = code == FaultCode::kEncoderJump || code == FaultCode::kJointSensorMismatch ||
                                code == FaultCode::kJointSensorLost;
  if (position_channel && failed != PositionChannel::kNone) return StopCategory::k2;
  return stop_category(code);
}

FaultScope fault_scope(FaultCode code) noexcept {
  switch (code) {
    // Checks of one joint's own measurement chain (its encoder, joint sensor, current
    // reading, drive) or of one joint's motion against its own limits: the other joints'
    // encoders, sensors and drives are separate, so their state stays trustworthy and their
    // commands still reach them. Holding them is what keeps the rest of the leg up.
    case FaultCode::kSoftLimit:
    case FaultCode::kHardLimit:
    case FaultCode::kVelocityLimit:
    case FaultCode::kTrackingError:
    case FaultCode::kHardLimitPredicted:
    case FaultCode::kOverspeed:
    case FaultCode::kHoldMotion:
    case FaultCode::kHoldOverpowered:
    case FaultCode::kOvercurrent:
    case FaultCode::kEncoderJump:
    case FaultCode::kEncoderFrozen:
    case FaultCode::kStaleFeedback:
    case FaultCode::kJointSensorMismatch:
    case FaultCode::kJointSensorLost:
    case FaultCode::kDriveFault:
    case FaultCode::kWindingTemperature:
      return FaultScope::kFaultyJoint;
    // The e-stop, the bus, the execution (overruns, non-finite numbers) and a drive that does
    // not follow its enable sequence concern every joint alike.
    default:
      return FaultScope::kAllJoints;
  }
}

FaultReaction fault_reaction(FaultCode code) noexcept {
  return stop_category(code) == StopCategory::k0 ? FaultReaction::kImmediateDisable : FaultReaction::kControlledStop;
}

}  // namespace llrr::firmware
