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
    case FaultCode::kOverruns: return "overruns";
    case FaultCode::kNonFiniteOutput: return "non-finite-output";
    case FaultCode::kEstop: return "estop";
  }
  return "unknown";
}

FaultReaction fault_reaction(FaultCode code) noexcept {
  switch (code) {
    // The position is still trustworthy and the drives still work, so holding the limb with
    // power is safer than letting it sink under gravity at zero duty.
    case FaultCode::kSoftLimit:
    case FaultCode::kVelocityLimit:
    case FaultCode::kTrackingError:
    // The winding is still below its limit when the estimate trips (the margin is the
    // board's): stopping along the soft-stop reference costs a fraction of a second of
    // current, far less than the thermal time constant, and does not drop the limb.
    case FaultCode::kWindingTemperature:
      return FaultReaction::kControlledStop;
    // Bus-off, no drive on the bus, a failed transport: no command reaches the drives, so a
    // controlled stop cannot be carried out whatever is chosen here. What holds the leg is
    // the drives' own command timeout (5 ms) into dynamic braking (PROTOCOL.md "Bridge off
    // means dynamic braking"); commanding disable states the same intent, so that nothing
    // re-enables when the bus comes back.
    case FaultCode::kBusError:
    case FaultCode::kBusOff:
    case FaultCode::kNoDriveOnBus:
    default:
      return FaultReaction::kImmediateDisable;
  }
}

}  // namespace llrr::firmware
