#include "firmware/safety/enable_refusal.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace llrr::firmware {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string joint_name(std::int8_t joint) {
  return joint >= 0 && static_cast<std::size_t>(joint) < hal::kJointCount
             ? hal::kJointNames[static_cast<std::size_t>(joint)]
             : "robot";
}

std::string code_tag(FaultCode code) {
  return std::string("fault ") + fault_name(code) + ", code " + std::to_string(static_cast<int>(code));
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

// The condition in the operator's terms; `code` and `joint` as in a FaultRecord.
std::string describe_condition(FaultCode code, std::int8_t joint, double value, const SafetyLimits& limits) {
  const std::string j = joint_name(joint);
  const JointSafetyLimits* l =
      joint >= 0 && static_cast<std::size_t>(joint) < hal::kJointCount ? &limits.joints[static_cast<std::size_t>(joint)]
                                                                        : nullptr;
  std::string what;
  switch (code) {
    case FaultCode::kDriveFault: {
      const auto bits = static_cast<std::uint16_t>(std::lround(std::isfinite(value) ? value : 0.0));
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04x", static_cast<unsigned>(bits));
      what = bits != 0 ? "the " + j + " drive reports a fault: " + drive_fault_names(bits) + ", drive fault bits " + hex
                       : "the " + j + " drive shows its fault status or dropped its enable (no fault bits)";
      break;
    }
    case FaultCode::kOvercurrent:
      what = "over-current on the " + j + ": " + format("%.3g A measured, limit %.3g A", value, l ? l->current_max_A : 0.0);
      break;
    case FaultCode::kEstop: what = "the e-stop is pressed"; break;
    case FaultCode::kStaleFeedback:
      what = std::isfinite(value) ? "the " + j + " drive's feedback is stale: " + format("last sample %.3f s old", value)
                                  : "no feedback from the " + j + " drive";
      break;
    case FaultCode::kHardLimit:
      what = "the " + j + " is beyond its hard limits: " +
             format("%.1f deg, allowed [%.1f, %.1f] deg", deg(value), l ? deg(l->hard_min_rad) : 0.0,
                    l ? deg(l->hard_max_rad) : 0.0);
      break;
    case FaultCode::kBusError: what = "the CAN transport failed (send or receive error)"; break;
    case FaultCode::kBusOff: what = "the CAN interface is bus-off"; break;
    case FaultCode::kNoDriveOnBus: what = "no drive acknowledges on the CAN bus (cable, drive power)"; break;
    case FaultCode::kJointSensorMismatch:
      what = "the " + j + "'s joint sensor and motor encoder disagree by " + format("%.2f deg", deg(value)) +
             " (gear slip, motor encoder or joint sensor failure)";
      break;
    case FaultCode::kJointSensorLost:
      what = value > 0.0 ? "the " + j + "'s joint sensor is lost: " + format("last ok sample %.3f s old", value)
                         : "the " + j + "'s joint sensor reports not-ok";
      break;
    case FaultCode::kNonFiniteOutput: what = "a non-finite estimate or reference on the " + j; break;
    default:
      what = std::string(fault_name(code)) + (joint >= 0 ? " on the " + j : "") + format(" (value %g)", value);
      break;
  }
  return what + " (" + code_tag(code) + ")";
}

}  // namespace

std::string drive_fault_names(std::uint16_t bits) {
  static constexpr std::pair<std::uint16_t, const char*> kNames[] = {
      {hal::drive_fault::kOvercurrent, "overcurrent"},   {hal::drive_fault::kOvertemperature, "overtemperature"},
      {hal::drive_fault::kUndervoltage, "undervoltage"}, {hal::drive_fault::kOvervoltage, "overvoltage"},
      {hal::drive_fault::kEncoder, "encoder"},           {hal::drive_fault::kCommandTimeout, "command-timeout"},
      {hal::drive_fault::kInternal, "internal"},
  };
  if (bits == 0) return "none";
  std::string out;
  std::uint16_t rest = bits;
  for (const auto& [bit, name] : kNames) {
    if ((bits & bit) == 0) continue;
    out += (out.empty() ? "" : ", ") + std::string(name);
    rest = static_cast<std::uint16_t>(rest & ~bit);
  }
  if (rest != 0) {
    char hex[24];
    std::snprintf(hex, sizeof hex, "unknown bits 0x%04x", static_cast<unsigned>(rest));
    out += (out.empty() ? "" : ", ") + std::string(hex);
  }
  return out;
}

std::string describe_enable_block(const EnableBlock& b, const SafetyLimits& limits) {
  switch (b.why) {
    case EnableRefusal::kNone: return "";
    case EnableRefusal::kNotConfigured: return "the supervisor is not configured";
    case EnableRefusal::kLatched:
      return "fault latched: " + describe_condition(b.code, b.joint, b.value, limits);
    case EnableRefusal::kBusy: return "the supervisor is not disabled and idle";
    case EnableRefusal::kCondition: return describe_condition(b.code, b.joint, b.value, limits);
    case EnableRefusal::kNoFeedback: return "no feedback from the " + joint_name(b.joint) + " drive";
    case EnableRefusal::kOutsideSoftLimits: {
      const JointSafetyLimits& l = limits.joints[static_cast<std::size_t>(b.joint >= 0 ? b.joint : 0)];
      return "the " + joint_name(b.joint) + " is outside its soft limits: " +
             format("%.1f deg, allowed [%.1f, %.1f] deg", deg(b.value), deg(l.soft_min_rad), deg(l.soft_max_rad)) +
             " (move the limb back by hand: the drives are back-drivable when disabled)";
    }
  }
  return "unknown";
}

}  // namespace llrr::firmware
