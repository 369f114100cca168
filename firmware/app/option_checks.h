#pragma once
// The checks of a session's options that need the board or the compiled exercise, so they
// cannot be made while parsing the command line. Each returns the refusal (or warning) text
// naming the option, or nothing. Not real-time: the session calls them before any drive is
// enabled.
#include <optional>
#include <string>

#include "firmware/app/session_core.h"
#include "firmware/config/board_config.h"

namespace llrr::firmware {

// --guidance with a controller other than impedance.
std::optional<std::string> inapplicable_option(const SessionCoreOptions& o, const BoardConfig& board);

// --observe-after-fault outside (0, 30] s (or not finite): the refusal naming option and value.
std::optional<std::string> observe_after_fault_refusal(double seconds);

// --duration beyond the planned end of the exercise: the session ends with the exercise.
std::optional<std::string> duration_beyond_end(const SessionCoreOptions& o, double planned_end_s);

}  // namespace llrr::firmware
