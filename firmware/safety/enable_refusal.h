#pragma once
// What refused a drive enable, in words for the operator: the cause, the joint, the measured
// value and its limit, the drive's own fault bits by name. Non-real-time (builds a string).
#include <cstdint>
#include <string>

#include "firmware/safety/supervisor.h"

namespace llrr::firmware {

// "overtemperature, encoder" for drive_fault bits; "none" for 0; unknown bits as 0x....
std::string drive_fault_names(std::uint16_t bits);

// E.g. "fault latched: the knee drive reports a fault: overtemperature, drive fault bits
// 0x0002 (fault drive-fault, code 30)". Empty for EnableRefusal::kNone.
std::string describe_enable_block(const EnableBlock& block, const SafetyLimits& limits);

}  // namespace llrr::firmware
