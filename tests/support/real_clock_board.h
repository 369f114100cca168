#pragma once
// The in-code twin of without_overrun_faults (board_text.h), for tests that edit a loaded
// BoardConfig: a real-clock session on a loaded or instrumented machine must not end on
// timing alone. Neither overrun rule may trip, and the simulated drives' command watchdog
// waits 1 s (a loop stalled past 5 ms would otherwise trip drive-fault 30, as the real drives
// would). The timing policy and the watchdog have their own virtual-clock tests.
#include "firmware/config/board_config.h"

namespace llrr::test {

inline void relax_for_real_clock(firmware::BoardConfig& b) {
  b.limits.max_consecutive_overruns = 1000;
  b.limits.max_overruns_in_window = b.limits.overrun_window_cycles;
  b.backend.plant.command_timeout_s = 1.0;
}

}  // namespace llrr::test
