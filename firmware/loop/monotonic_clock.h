#pragma once
#include "hal/clock.h"

namespace llrr::firmware {

// The real clock: CLOCK_MONOTONIC, absolute-time sleeps (clock_nanosleep TIMER_ABSTIME), so
// pacing never accumulates drift from the time spent computing.
class MonotonicClock final : public hal::Clock {
 public:
  // Real-time safe, never blocks.
  hal::TimeNs now() noexcept override;
  // Real-time safe; blocks the calling thread until t (ns, CLOCK_MONOTONIC), retrying on EINTR.
  void sleep_until(hal::TimeNs t) noexcept override;
};

}  // namespace llrr::firmware
