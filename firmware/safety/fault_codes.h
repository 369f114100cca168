#pragma once
// Stable fault codes: the numbers are part of the telemetry and summary.json interface.
// Never renumber; add new codes at the end of their group.
#include <cstdint>

namespace llrr::firmware {

enum class FaultCode : std::uint16_t {
  kNone = 0,
  // Position / motion limits
  kSoftLimit = 10,        // soft position limit crossed: controlled stop
  kHardLimit = 11,        // hard position limit crossed: immediate disable
  kVelocityLimit = 12,
  kTrackingError = 13,    // |q_ref - q| too large (patient resisting, spasticity): controlled stop
  // Sensors
  kOvercurrent = 20,      // measured motor current above the limit
  kEncoderJump = 21,      // implausible step between two samples
  kEncoderFrozen = 22,    // counts unchanged while the joint should be moving
  kStaleFeedback = 23,    // no fresh sample for too long
  // Drives and bus
  kDriveFault = 30,       // drive reported a fault bit
  kDriveEnableTimeout = 31,
  kBusError = 32,         // transport reported errors (bus-off, error-passive...)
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

const char* fault_name(FaultCode code) noexcept;

}  // namespace llrr::firmware
