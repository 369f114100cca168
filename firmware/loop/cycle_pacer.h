#pragma once
// The loop's pacing on an absolute time grid, shared by the control loop and llrr-rtcheck so
// that what the check measures is what the controller does. Start times are t0 + k·period;
// a cycle that ends after the next start time is an overrun, and the slots it overran are
// skipped (the next cycle starts at once, on the grid's latest lost slot, never a burst of
// catch-up cycles). Real-time safe: arithmetic only.
#include <cstdint>

#include "hal/types.h"

namespace llrr::firmware {

class CyclePacer {
 public:
  explicit CyclePacer(hal::TimeNs period_ns) noexcept : period_ns_(period_ns) {}

  void start(hal::TimeNs t0_ns) noexcept { next_ns_ = t0_ns; }
  // When the coming cycle is due (sleep until then).
  hal::TimeNs next_ns() const noexcept { return next_ns_; }
  hal::TimeNs period_ns() const noexcept { return period_ns_; }

  // The cycle that was due at next_ns() ended at end_ns. Returns how many start times it
  // overran: 0 on time, 1 when it ended within one period after the next start time, k when
  // it stalled through k of them. Moves next_ns() to the next start time to use.
  // The cycle due at next_ns() woke at wake_ns. Returns how many later start times had already
  // passed (an oversleep or a stall before the cycle began: 0 when it woke within its slot)
  // and moves next_ns() onto the latest of them, so finish() counts only this cycle's own
  // overrun and a stall is counted once.
  // A start time reached exactly is not missed (here and in finish()).
  std::int64_t late(hal::TimeNs wake_ns) noexcept {
    if (wake_ns <= next_ns_ + period_ns_) return 0;
    const std::int64_t lost = (wake_ns - next_ns_ - 1) / period_ns_;
    next_ns_ += lost * period_ns_;
    return lost;
  }

  std::int64_t finish(hal::TimeNs end_ns) noexcept {
    next_ns_ += period_ns_;
    if (end_ns <= next_ns_) return 0;
    const std::int64_t lost = (end_ns - next_ns_ - 1) / period_ns_;
    next_ns_ += lost * period_ns_;
    return 1 + lost;
  }

 private:
  hal::TimeNs period_ns_;
  hal::TimeNs next_ns_ = 0;
};

}  // namespace llrr::firmware
