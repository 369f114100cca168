#pragma once
// CiA 301 emergency error codes and error-register bits for the drive faults of hal/types.h.
// Codes follow CiA 301 table 21 (and CiA 402 where 301 only names the class).
#include <cstdint>

#include "hal/types.h"

namespace llrr::hal {

namespace emcy_code {
inline constexpr std::uint16_t kErrorReset = 0x0000;        // all faults cleared
inline constexpr std::uint16_t kOvercurrent = 0x2310;       // continuous over-current
inline constexpr std::uint16_t kOvervoltage = 0x3210;       // DC-link over-voltage
inline constexpr std::uint16_t kUndervoltage = 0x3220;      // DC-link under-voltage
inline constexpr std::uint16_t kOvertemperature = 0x4210;   // excess device temperature
inline constexpr std::uint16_t kInternalSoftware = 0x6100;  // internal software
inline constexpr std::uint16_t kEncoder = 0x7305;           // incremental sensor 1 fault
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;       // command (RPDO) timeout
}  // namespace emcy_code

namespace error_register {
inline constexpr std::uint8_t kGeneric = 1u << 0;
inline constexpr std::uint8_t kCurrent = 1u << 1;
inline constexpr std::uint8_t kVoltage = 1u << 2;
inline constexpr std::uint8_t kTemperature = 1u << 3;
inline constexpr std::uint8_t kCommunication = 1u << 4;
inline constexpr std::uint8_t kManufacturer = 1u << 7;
}  // namespace error_register

inline constexpr std::uint16_t kAllDriveFaults =
    drive_fault::kOvercurrent | drive_fault::kOvertemperature | drive_fault::kUndervoltage |
    drive_fault::kOvervoltage | drive_fault::kEncoder | drive_fault::kCommandTimeout | drive_fault::kInternal;
inline constexpr std::uint16_t kAllStatusBits =
    status::kReady | status::kEnabled | status::kFault | status::kSafeTorqueOff | status::kMotorPower;

// The DBC's name of one drive_fault bit without its "fault_" prefix (llrr.dbc, PROTOCOL.md
// FEEDBACK byte 6): what start-up refusals and tools print. "unknown" for anything else.
constexpr const char* drive_fault_name(std::uint16_t bit) noexcept {
  switch (bit) {
    case drive_fault::kOvercurrent: return "overcurrent";
    case drive_fault::kOvertemperature: return "overtemperature";
    case drive_fault::kUndervoltage: return "undervoltage";
    case drive_fault::kOvervoltage: return "overvoltage";
    case drive_fault::kEncoder: return "encoder";
    case drive_fault::kCommandTimeout: return "command_timeout";
    case drive_fault::kInternal: return "internal";
    default: return "unknown";
  }
}

// The EMCY code a drive sends when `new_fault` (one drive_fault bit) latches.
constexpr std::uint16_t emcy_code_for(std::uint16_t new_fault) noexcept {
  switch (new_fault) {
    case drive_fault::kOvercurrent: return emcy_code::kOvercurrent;
    case drive_fault::kOvertemperature: return emcy_code::kOvertemperature;
    case drive_fault::kUndervoltage: return emcy_code::kUndervoltage;
    case drive_fault::kOvervoltage: return emcy_code::kOvervoltage;
    case drive_fault::kEncoder: return emcy_code::kEncoder;
    case drive_fault::kCommandTimeout: return emcy_code::kRpdoTimeout;
    default: return emcy_code::kInternalSoftware;
  }
}

// Object 1001h as a drive holding `faults` reports it; 0 exactly when no fault is latched.
constexpr std::uint8_t error_register_for(std::uint16_t faults) noexcept {
  if (faults == 0) return 0;
  std::uint8_t r = error_register::kGeneric;
  if (faults & drive_fault::kOvercurrent) r |= error_register::kCurrent;
  if (faults & (drive_fault::kUndervoltage | drive_fault::kOvervoltage)) r |= error_register::kVoltage;
  if (faults & drive_fault::kOvertemperature) r |= error_register::kTemperature;
  if (faults & drive_fault::kCommandTimeout) r |= error_register::kCommunication;
  if (faults & (drive_fault::kEncoder | drive_fault::kInternal)) r |= error_register::kManufacturer;
  return r;
}

}  // namespace llrr::hal
