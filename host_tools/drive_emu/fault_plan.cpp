#include "host_tools/drive_emu/fault_plan.h"

#include <stdexcept>

#include "hal/can_protocol/emcy_codes.h"
#include "sim/cli/number_text.h"

namespace llrr::tools {
namespace {

double parse_number(const std::string& text, const std::string& spec, const char* what) {
  const cli::ParsedNumber n = cli::parse_number_text(text);
  if (n.status != cli::NumberStatus::kFinite) {
    throw std::invalid_argument("'" + spec + "': " + what + " " + cli::number_problem(text, n));
  }
  if (n.value < 0.0) throw std::invalid_argument("'" + spec + "': " + what + " '" + text + "' is negative");
  return n.value;
}

}  // namespace

int parse_joint_name(const std::string& name) {
  if (name == "hip" || name == "0") return 0;
  if (name == "knee" || name == "1") return 1;
  if (name == "ankle" || name == "2") return 2;
  throw std::invalid_argument("unknown joint '" + name + "' (hip, knee or ankle)");
}

TimedJointFault parse_joint_at(const std::string& spec, bool time_required, bool counts_allowed) {
  TimedJointFault f;
  f.spec = spec;
  std::string rest = spec;
  const auto at = rest.find('@');
  if (at == std::string::npos) {
    if (time_required) throw std::invalid_argument("'" + spec + "': expected JOINT@T");
    f.joint = parse_joint_name(rest);
    return f;
  }
  f.joint = parse_joint_name(rest.substr(0, at));
  std::string t = rest.substr(at + 1);
  const auto colon = t.find(':');
  if (colon != std::string::npos) {
    if (!counts_allowed) throw std::invalid_argument("'" + spec + "': no :COUNTS for this fault");
    const std::string c = t.substr(colon + 1);
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(c, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != c.size() || v == 0 || v < -(1LL << 23) || v > (1LL << 23)) {
      throw std::invalid_argument("'" + spec + "': COUNTS '" + c + "' must be a non-zero integer within +-2^23");
    }
    f.counts = static_cast<std::int32_t>(v);
    t = t.substr(0, colon);
  }
  f.t_s = parse_number(t, spec, "time");
  return f;
}

BootFault parse_boot_fault(const std::string& spec) {
  BootFault b;
  b.spec = spec;
  const auto colon = spec.find(':');
  b.joint = parse_joint_name(spec.substr(0, colon));
  const std::string name = colon == std::string::npos ? "internal" : spec.substr(colon + 1);
  for (std::uint16_t bit = 1; bit <= hal::kAllDriveFaults; bit = static_cast<std::uint16_t>(bit << 1)) {
    // The command timeout is the watchdog's, not a hardware fault a drive boots with.
    if (bit == hal::drive_fault::kCommandTimeout || name != hal::drive_fault_name(bit)) continue;
    b.bits = bit;
    return b;
  }
  throw std::invalid_argument("'" + spec + "': unknown fault '" + name +
                              "' (overcurrent, overtemperature, undervoltage, overvoltage, encoder or internal)");
}

void parse_error_passive(const std::string& spec, FaultPlan& plan) {
  const auto colon = spec.find(':');
  plan.error_passive_s = parse_number(spec.substr(0, colon), spec, "time");
  if (colon == std::string::npos) return;
  const double n = parse_number(spec.substr(colon + 1), spec, "count");
  if (n < 1.0 || n > 1000.0 || n != static_cast<double>(static_cast<int>(n))) {
    throw std::invalid_argument("'" + spec + "': count must be an integer in [1, 1000]");
  }
  plan.error_passive_frames = static_cast<int>(n);
}

void parse_drop(const std::string& spec, FaultPlan& plan) {
  const auto at = spec.find('@');
  plan.drop_feedback_pct = parse_number(spec.substr(0, at), spec, "percentage");
  if (plan.drop_feedback_pct > 100.0) throw std::invalid_argument("'" + spec + "': percentage above 100");
  plan.drop_from_s = at == std::string::npos ? 0.0 : parse_number(spec.substr(at + 1), spec, "time");
}

}  // namespace llrr::tools
