#include "firmware/app/injection.h"

#include <cmath>
#include <stdexcept>

#include "sim/cli/number_text.h"

namespace llrr::firmware {
namespace {

constexpr const char* kInjectForms =
    "encoder-jump:JOINT@T, encoder-freeze:JOINT@T, drive-fault:JOINT@T, overcurrent:JOINT@T, estop@T, overruns:N@T, stall:MS@T, "
    "joint-sensor-stuck:JOINT@T, joint-sensor-jump:JOINT:DEG@T, joint-sensor-noise:JOINT:DEG[:S]@T "
    "(JOINT hip|knee|ankle, T seconds from the start, DEG degrees, S seconds)";
constexpr double kJointSensorJumpMax_deg = 180.0;
constexpr double kJointSensorNoiseMax_deg = 90.0;
constexpr double kJointSensorNoiseDefault_s = 0.1;
constexpr double kJointSensorNoiseMax_s = 3600.0;

[[noreturn]] void bad(const std::string& option, const std::string& spec, const std::string& what,
                      const char* forms) {
  throw std::invalid_argument(option + " '" + spec + "': " + what + "; expected " + forms);
}

int parse_joint(const std::string& s) {
  if (s == "hip") return 0;
  if (s == "knee") return 1;
  if (s == "ankle") return 2;
  return -1;
}

// A whole-text finite number (sim/cli/number_text.h), else a refusal saying which it is not.
double number(const std::string& option, const std::string& spec, const char* what, const std::string& text,
              const char* forms) {
  const cli::ParsedNumber n = cli::parse_number_text(text);
  if (n.status != cli::NumberStatus::kFinite) bad(option, spec, std::string(what) + " " + cli::number_problem(text, n), forms);
  return n.value;
}

// joint-sensor-jump:JOINT:DEG and joint-sensor-noise:JOINT:DEG[:S] (`arg` is after the kind).
Injection joint_sensor_value(Injection inj, const std::string& kind, const std::string& arg) {
  const std::string opt = "--inject";
  const std::string& spec = inj.spec;
  const bool noise = kind == "joint-sensor-noise";
  const auto c1 = arg.find(':');
  const std::string joint = arg.substr(0, c1);
  inj.joint = parse_joint(joint);
  if (inj.joint < 0) bad(opt, spec, "joint '" + joint + "' is not hip, knee or ankle", kInjectForms);
  if (c1 == std::string::npos) bad(opt, spec, kind + " needs DEG after the joint", kInjectForms);
  const std::string rest = arg.substr(c1 + 1);
  const auto c2 = rest.find(':');
  if (c2 != std::string::npos && !noise) bad(opt, spec, kind + " takes JOINT:DEG only", kInjectForms);
  const std::string deg = rest.substr(0, c2);
  inj.value_deg = number(opt, spec, "angle", deg, kInjectForms);
  if (noise) {
    inj.kind = InjectionKind::kJointSensorNoise;
    if (!(inj.value_deg > 0.0) || inj.value_deg > kJointSensorNoiseMax_deg) {
      bad(opt, spec, "noise '" + deg + "' is not in (0, " + cli::number_g(kJointSensorNoiseMax_deg) + "] deg", kInjectForms);
    }
    inj.duration_s = kJointSensorNoiseDefault_s;
    if (c2 != std::string::npos) {
      const std::string s = rest.substr(c2 + 1);
      inj.duration_s = number(opt, spec, "duration", s, kInjectForms);
      if (!(inj.duration_s > 0.0) || inj.duration_s > kJointSensorNoiseMax_s) {
        bad(opt, spec, "duration '" + s + "' is not in (0, " + cli::number_g(kJointSensorNoiseMax_s) + "] s", kInjectForms);
      }
    }
  } else {
    inj.kind = InjectionKind::kJointSensorJump;
    if (inj.value_deg == 0.0 || std::fabs(inj.value_deg) > kJointSensorJumpMax_deg) {
      bad(opt, spec, "jump '" + deg + "' is not a non-zero angle within +-" + cli::number_g(kJointSensorJumpMax_deg) + " deg",
          kInjectForms);
    }
  }
  return inj;
}

}  // namespace

const char* injection_kind_name(InjectionKind k) noexcept {
  switch (k) {
    case InjectionKind::kEncoderJump: return "encoder-jump";
    case InjectionKind::kEncoderFreeze: return "encoder-freeze";
    case InjectionKind::kDriveFault: return "drive-fault";
    case InjectionKind::kOvercurrent: return "overcurrent";
    case InjectionKind::kEstop: return "estop";
    case InjectionKind::kOverruns: return "overruns";
    case InjectionKind::kStall: return "stall";
    case InjectionKind::kJointSensorStuck: return "joint-sensor-stuck";
    case InjectionKind::kJointSensorJump: return "joint-sensor-jump";
    case InjectionKind::kJointSensorNoise: return "joint-sensor-noise";
  }
  return "unknown";
}

Injection parse_injection(const std::string& spec) {
  const std::string opt = "--inject";
  Injection inj;
  inj.spec = spec;
  const auto at = spec.rfind('@');
  if (at == std::string::npos) bad(opt, spec, "missing '@T'", kInjectForms);
  const std::string head = spec.substr(0, at);
  const std::string t_text = spec.substr(at + 1);
  inj.t_s = number(opt, spec, "time", t_text, kInjectForms);
  if (inj.t_s < 0.0) bad(opt, spec, "time '" + t_text + "' is negative (seconds from the start, >= 0)", kInjectForms);
  const auto colon = head.find(':');
  const std::string kind = head.substr(0, colon);
  const std::string arg = colon == std::string::npos ? std::string() : head.substr(colon + 1);
  if (kind == "estop") {
    if (colon != std::string::npos) bad(opt, spec, "estop takes no argument", kInjectForms);
    inj.kind = InjectionKind::kEstop;
    return inj;
  }
  if (kind == "overruns") {
    const double n = number(opt, spec, "count", arg, kInjectForms);
    if (n < 1.0 || n > 1e6 || n != std::floor(n)) {
      bad(opt, spec, "count '" + arg + "' is not an integer in [1, 1000000]", kInjectForms);
    }
    inj.kind = InjectionKind::kOverruns;
    inj.count = static_cast<int>(n);
    return inj;
  }
  if (kind == "stall") {
    const double ms = number(opt, spec, "stall", arg, kInjectForms);
    if (!(ms > 0.0 && ms <= 10000.0)) bad(opt, spec, "stall '" + arg + "' ms is not in (0, 10000]", kInjectForms);
    inj.kind = InjectionKind::kStall;
    inj.value_deg = ms;  // the stall's length in ms (the generic value field)
    return inj;
  }
  if (kind == "joint-sensor-jump" || kind == "joint-sensor-noise") return joint_sensor_value(inj, kind, arg);
  if (kind == "encoder-jump") {
    inj.kind = InjectionKind::kEncoderJump;
  } else if (kind == "encoder-freeze") {
    inj.kind = InjectionKind::kEncoderFreeze;
  } else if (kind == "drive-fault") {
    inj.kind = InjectionKind::kDriveFault;
  } else if (kind == "overcurrent") {
    inj.kind = InjectionKind::kOvercurrent;
  } else if (kind == "joint-sensor-stuck") {
    inj.kind = InjectionKind::kJointSensorStuck;
  } else {
    bad(opt, spec, "unknown fault '" + kind + "'", kInjectForms);
  }
  inj.joint = parse_joint(arg);
  if (inj.joint < 0) bad(opt, spec, "joint '" + arg + "' is not hip, knee or ankle", kInjectForms);
  return inj;
}

PatientTorque parse_patient_torque(const std::string& spec) {
  constexpr const char* kForm = "JOINT:NM@T (JOINT hip|knee|ankle, NM torque in N m within +-100, T seconds >= 0)";
  const std::string opt = "--patient-torque";
  PatientTorque p;
  p.spec = spec;
  const auto colon = spec.find(':');
  const auto at = spec.rfind('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) bad(opt, spec, "malformed", kForm);
  const std::string joint = spec.substr(0, colon);
  const std::string nm = spec.substr(colon + 1, at - colon - 1);
  const std::string t = spec.substr(at + 1);
  p.joint = parse_joint(joint);
  if (p.joint < 0) bad(opt, spec, "joint '" + joint + "' is not hip, knee or ankle", kForm);
  p.torque_Nm = number(opt, spec, "torque", nm, kForm);
  if (std::fabs(p.torque_Nm) > 100.0) bad(opt, spec, "torque '" + nm + "' is not within +-100 N m", kForm);
  p.t_s = number(opt, spec, "time", t, kForm);
  if (p.t_s < 0.0) bad(opt, spec, "time '" + t + "' is negative (seconds from the start, >= 0)", kForm);
  return p;
}

}  // namespace llrr::firmware
