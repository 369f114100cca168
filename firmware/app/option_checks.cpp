#include "firmware/app/option_checks.h"

#include <cmath>
#include <cstdio>

#include "sim/cli/number_text.h"

namespace llrr::firmware {
namespace {

std::string seconds(double t_s) { return cli::number_g(t_s) + " s"; }

}  // namespace

std::optional<std::string> inapplicable_option(const SessionCoreOptions& o, const BoardConfig& board) {
  if (o.guidance_percent && board.controller.type != "impedance") {
    return "--guidance applies to the impedance controller only; this session's controller is " +
           board.controller.type + (o.controller.empty() ? " (the board's controller.type)" : " (--controller)") +
           "; add --controller impedance";
  }
  return std::nullopt;
}

std::optional<std::string> duration_beyond_end(const SessionCoreOptions& o, double planned_end_s) {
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
