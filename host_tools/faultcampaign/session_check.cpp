#include "host_tools/faultcampaign/session_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace llrr::tools::faultcampaign {
namespace {

using nlohmann::json;

// Exit codes of llrr-firmware (firmware/app/session.h) and the `end` each must come with.
struct ExitMeaning {
  int code;
  const char* end;
  const char* outcome;
};
constexpr std::array<ExitMeaning, 6> kExits{{{0, "completed", "completed"},
                                             {1, "refused", "refused"},
                                             {2, "fault", "fault"},
                                             {3, "error", "error"},
                                             {4, "stopped", "stopped"},
                                             {5, "telemetry-lost", "record-loss"}}};

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::optional<double> finite_number(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  const double v = j[key].get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// Reads the truth block; a session that ran on the plant must have one.
void read_truth(const json& truth, SessionVerdict& v) {
  static constexpr std::array<const char*, 3> kJoint{"hip", "knee", "ankle"};
  if (truth.contains("min_margin_to_hard_limit_deg") && truth["min_margin_to_hard_limit_deg"].is_array()) {
    const json& m = truth["min_margin_to_hard_limit_deg"];
    for (std::size_t j = 0; j < 3 && j < m.size(); ++j) {
      const double d = m[j].get<double>();
      v.min_margin_deg = v.min_margin_deg ? std::min(*v.min_margin_deg, d) : d;
      if (d < 0.0) v.violations.push_back(std::string("the ") + kJoint[j] + " went " + number(-d) + " deg past a hard limit");
    }
  }
  if (truth.contains("end_stop_peak_torque_Nm")) {
    const json& e = truth["end_stop_peak_torque_Nm"];
    for (std::size_t j = 0; j < 3 && j < e.size(); ++j) {
      const double t = e[j].get<double>();
      v.end_stop_peak_Nm = std::max(v.end_stop_peak_Nm, t);
      if (t > 0.0) v.violations.push_back(std::string("the ") + kJoint[j] + " hit its end stop (" + number(t) + " N m)");
    }
  }
  if (truth.contains("standstill") && truth["standstill"].contains("reached")) {
    v.standstill = truth["standstill"]["reached"].get<bool>();
  }
  if (truth.contains("moved_after_power_off_deg")) {
    for (const json& m : truth["moved_after_power_off_deg"]) {
      if (m.is_number()) v.max_moved_after_off_deg = std::max(v.max_moved_after_off_deg.value_or(0.0), m.get<double>());
    }
  }
}

}  // namespace

std::optional<double> latency_bound_s(const DrawnFault& f, const LatencyContext& c) {
  // Two periods: the cycle that applies the fault reads it in its own feedback or in the
  // next read, and the supervisor acts in that cycle (latency 0, firmware/safety/README.md).
  const double cycle = 2.0 * c.period_s;
  switch (f.kind) {
    case FaultKind::kEncoderJump:
    case FaultKind::kDriveFault:
    case FaultKind::kOvercurrent:
    case FaultKind::kEstop:
      return cycle;
    case FaultKind::kOverruns:
      // Each injected cycle computes 1.5 periods; the N-th in a row faults.
      return c.overruns_threshold * 1.5 * c.period_s + cycle;
    case FaultKind::kStall:
      // The late wake after the stall is the cycle that counts it.
      return f.count * 1e-3 + cycle;
    case FaultKind::kJointSensorJump:
      // Drawn at three tolerances or more: the next sample shows it.
      return c.joint_sensor_period_s + cycle;
    case FaultKind::kEncoderFreeze:
    case FaultKind::kJointSensorStuck:
    case FaultKind::kJointSensorNoise:
      return std::nullopt;
  }
  return std::nullopt;
}

SessionVerdict check_session(const SessionPlan& plan, const ProcessEnd& end, const std::string& summary_json,
                             const LatencyContext& c) {
  SessionVerdict v;
  if (end.timed_out) {
    v.outcome = "hang";
    v.violations.push_back("no exit within the campaign's session timeout");
    return v;
  }
  if (end.signal != 0) {
    v.outcome = "crash";
    v.violations.push_back("killed by signal " + std::to_string(end.signal));
    return v;
  }
  const auto meaning = std::find_if(kExits.begin(), kExits.end(), [&](const ExitMeaning& m) { return m.code == end.exit_code; });
  if (meaning == kExits.end()) {
    v.outcome = "error";
    v.violations.push_back("exit code " + std::to_string(end.exit_code) + " is not one llrr-firmware documents");
    return v;
  }
  v.outcome = meaning->outcome;
  if (summary_json.empty()) {
    // A refusal before the output directory exists writes nothing; anything else must.
    if (end.exit_code != 1) v.violations.push_back("exit " + std::to_string(end.exit_code) + " without summary.json");
    return v;
  }
  json s;
  try {
    s = json::parse(summary_json);
  } catch (const json::exception& e) {
    v.violations.push_back(std::string("summary.json does not parse: ") + e.what());
    return v;
  }
  const std::string recorded_end = s.value("end", std::string());
  if (s.contains("reason") && s["reason"].is_string()) v.reason = s["reason"].get<std::string>();
  if (recorded_end != meaning->end) {
    v.violations.push_back("exit " + std::to_string(end.exit_code) + " but summary.json says end '" + recorded_end + "'");
  }
  const json faults = s.contains("faults") ? s["faults"] : json::array();
  std::optional<double> first_fault_t;
  if (!faults.empty()) {
    v.first_fault = faults[0].value("name", std::string());
    first_fault_t = finite_number(faults[0], "t_s");
  }
  if (end.exit_code == 0 && !faults.empty()) v.violations.push_back("exit 0 with faults recorded (" + v.first_fault + ")");
  if (end.exit_code == 2 && faults.empty()) v.violations.push_back("exit 2 without a recorded fault");
  if (end.exit_code == 3 || end.exit_code == 4 || end.exit_code == 5) {
    v.violations.push_back("session ended '" + recorded_end + "': " + s.value("reason", std::string()));
  }

  const json inj = s.contains("injections") ? s["injections"] : json::array();
  for (const DrawnFault& f : plan.faults) {
    FaultOutcome o;
    o.spec = f.spec;
    o.bound_s = latency_bound_s(f, c);
    for (const json& i : inj) {
      if (i.value("spec", std::string()) != f.spec) continue;
      const std::optional<double> t_inject = finite_number(i, "t_inject_s");
      const std::optional<double> t_detect = finite_number(i, "t_detect_s");
      // Injected into a session that had already faulted: nothing left to detect.
      o.applied = t_inject.has_value() && !(first_fault_t && *t_inject > *first_fault_t + 1e-9);
      if (o.applied && t_detect) o.latency_s = *t_detect - *t_inject;
    }
    if (o.applied && o.bound_s) {
      if (!o.latency_s) {
        v.violations.push_back(f.spec + " was never detected (bound " + number(*o.bound_s * 1e3) + " ms)");
      } else if (*o.latency_s > *o.bound_s + 1e-9) {
        v.violations.push_back(f.spec + " detected after " + number(*o.latency_s * 1e3) + " ms (bound " +
                               number(*o.bound_s * 1e3) + " ms)");
      }
    }
    v.faults.push_back(o);
  }
  if (s.contains("truth") && s["truth"].is_object()) {
    read_truth(s["truth"], v);
  } else if (end.exit_code != 1) {
    v.violations.push_back("summary.json has no truth block (the campaign needs the plant backend)");
  }
  return v;
}

}  // namespace llrr::tools::faultcampaign
