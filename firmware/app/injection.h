#pragma once
// The --inject and --patient-torque specs of llrr-firmware, parsed once before a session.
// Not real-time. Parse errors are std::invalid_argument with the spec and what is allowed.
#include <array>
#include <string>

namespace llrr::firmware {

enum class InjectionKind {
  kEncoderJump,    // encoder-jump:JOINT@T   the encoder count jumps by 10 deg of joint angle
  kEncoderFreeze,  // encoder-freeze:JOINT@T the encoder count stops changing
  kDriveFault,     // drive-fault:JOINT@T    the drive reports an internal fault (and opens)
  kOvercurrent,    // overcurrent:JOINT@T    the current sensor reads 1.5 x the joint's limit
  kEstop,          // estop@T                the e-stop is pressed (drive power cut)
  kOverruns,       // overruns:N@T           N cycles in a row each compute 1.5 periods
  kStall,          // stall:MS@T             one cycle computes MS ms (a preempted loop)
  // The joint-side sensor (plant backend in a world):
  kJointSensorStuck,  // joint-sensor-stuck:JOINT@T       it repeats its last reading
  kJointSensorJump,   // joint-sensor-jump:JOINT:DEG@T    its angle jumps by DEG
  kJointSensorNoise,  // joint-sensor-noise:JOINT:DEG[:S]@T  noise of DEG std for S s (0.1)
};

struct Injection {
  std::string spec;  // as given
  InjectionKind kind = InjectionKind::kEstop;
  int joint = -1;    // 0 hip, 1 knee, 2 ankle; -1 when not joint-specific
  int count = 0;     // kOverruns: N
  double value_deg = 0.0;   // kJointSensorJump: the jump; kJointSensorNoise: the noise's std
  double duration_s = 0.0;  // kJointSensorNoise: how long the burst lasts
  double t_s = 0.0;  // seconds from the session start
};

struct PatientTorque {
  std::string spec;  // JOINT:NM@T
  int joint = 0;
  double torque_Nm = 0.0;
  double t_s = 0.0;  // the step begins here and lasts to the end
};

Injection parse_injection(const std::string& spec);
PatientTorque parse_patient_torque(const std::string& spec);
const char* injection_kind_name(InjectionKind k) noexcept;

}  // namespace llrr::firmware
