#pragma once
#include "hal/types.h"

namespace llrr::hal {

// Time as an interface, so simulation runs in lockstep and faster than real time.
class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time in ns. Real-time safe, never blocks.
  virtual TimeNs now() noexcept = 0;
  // Sleeps until absolute time t (returns at once if t has passed). Real-time safe; the real
  // clock blocks in clock_nanosleep, the virtual clock just sets now() to t.
  virtual void sleep_until(TimeNs t) noexcept = 0;
};

}  // namespace llrr::hal
