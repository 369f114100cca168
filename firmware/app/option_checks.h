#pragma once
// The checks of llrr-firmware's options that need the board or the compiled exercise, so
// they cannot be made while parsing the command line. Each returns the refusal (or warning)
// text naming the option, or nothing. Not real-time: run_session calls them before any
// drive is enabled.
#include <optional>
#include <string>

#include "firmware/app/session.h"
#include "firmware/config/board_config.h"

namespace llrr::firmware {

// An option that cannot apply to this board's controller or backend: --guidance with a
// controller other than impedance; on a backend other than the plant, --world,
// --start-q-deg, --patient-torque and every --inject fault except overruns:N (those act on the
// simulated plant); on the plant without a world, the joint-sensor faults (it has none).
std::optional<std::string> inapplicable_option(const SessionOptions& o, const BoardConfig& board);

// An --inject or --patient-torque time after the session's planned end (settle + exercise,
// or --duration when shorter): it would never be applied.
std::optional<std::string> event_after_end(const SessionOptions& o, double planned_end_s);

// --observe-after-fault outside (0, 30] s (or not finite): the refusal naming option and value.
std::optional<std::string> observe_after_fault_refusal(double seconds);

// --duration beyond the planned end of the exercise: the session ends with the exercise.
std::optional<std::string> duration_beyond_end(const SessionOptions& o, double planned_end_s);

}  // namespace llrr::firmware
