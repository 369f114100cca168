#include "firmware/app/option_checks.h"

#include <cmath>
#include <cstdio>

#include "sim/cli/number_text.h"

namespace llrr::firmware {
namespace {

std::string seconds(double t_s) { return cli::number_g(t_s) + " s"; }

bool acts_on_the_plant(InjectionKind k) { return k != InjectionKind::kOverruns && k != InjectionKind::kStall; }

bool acts_on_a_joint_sensor(InjectionKind k) {
  return k == InjectionKind::kJointSensorStuck || k == InjectionKind::kJointSensorJump ||
         k == InjectionKind::kJointSensorNoise;
}

}  // namespace

std::optional<std::string> inapplicable_option(const SessionOptions& o, const BoardConfig& board) {
  if (o.guidance_percent && board.controller.type != "impedance") {
    return "--guidance applies to the impedance controller only; this session's controller is " +
           board.controller.type + (o.controller.empty() ? " (the board's controller.type)" : " (--controller)") +
           "; add --controller impedance";
  }
  if (board.backend.type == "plant") {
    // Without a world the plant has no joint-side sensors to fail.
    if (!board.backend.plant.world.empty()) return std::nullopt;
    for (const Injection& i : o.injections) {
      if (acts_on_a_joint_sensor(i.kind)) {
        return "--inject " + i.spec + " needs a world with joint sensors (board " + board.file +
               " names no backend.plant.world); add --world FILE, e.g. boards/sim/worlds/nominal.yaml";
      }
    }
    return std::nullopt;
  }
  const std::string where = " needs the plant backend (board " + board.file + " has backend.type: " +
                            board.backend.type + "); on a bench, llrr-drive-emu injects drive-side faults";
  if (!o.world.empty()) return "--world " + o.world + where + " (llrr-drive-emu --world sets the bench's world)";
  if (o.start_q_deg) return "--start-q-deg" + where;
  for (const Injection& i : o.injections) {
    if (acts_on_the_plant(i.kind)) return "--inject " + i.spec + where + " (only overruns:N@T applies here)";
  }
  if (!o.patient_torques.empty()) return "--patient-torque " + o.patient_torques.front().spec + where;
  return std::nullopt;
}

std::optional<std::string> event_after_end(const SessionOptions& o, double planned_end_s) {
  const bool by_duration = o.duration_s > 0.0 && o.duration_s == planned_end_s;
  const std::string end = " is after the session's planned end at " + seconds(planned_end_s) +
                          (by_duration ? " (--duration)" : " (settle and exercise)") + ": it would never be applied";
  // The hook applies an event on the first cycle at or after its time, with this slack.
  constexpr double kSlack_s = 1e-9;
  for (const Injection& i : o.injections) {
    if (i.t_s > planned_end_s + kSlack_s) return "--inject " + i.spec + ": time " + seconds(i.t_s) + end;
  }
  for (const PatientTorque& p : o.patient_torques) {
    if (p.t_s > planned_end_s + kSlack_s) return "--patient-torque " + p.spec + ": time " + seconds(p.t_s) + end;
  }
  return std::nullopt;
}

std::optional<std::string> duration_beyond_end(const SessionOptions& o, double planned_end_s) {
  if (o.duration_s <= planned_end_s) return std::nullopt;
  return "--duration " + seconds(o.duration_s) + " is after the exercise's planned end at " + seconds(planned_end_s) +
         ": the session ends with the exercise";
}

std::optional<std::string> observe_after_fault_refusal(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0 && seconds <= 30.0) return std::nullopt;
  char v[64];
  std::snprintf(v, sizeof v, "%g", seconds);
  return std::string("--observe-after-fault ") + v + ": must be in (0, 30] s";
}

}  // namespace llrr::firmware
