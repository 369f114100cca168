#pragma once
// The simulation clock: time only moves when the loop sleeps, so the plant (advanced by the
// backend's read to this clock's now()) runs in lockstep, deterministically and as fast as
// the host computes. Computing costs no virtual time unless someone charges it with
// advance(): that is how `overruns:N@T` makes N cycles each "compute" 1.5 periods and miss
// their deadlines, independent of the host's speed.
#include "hal/clock.h"

namespace llrr::firmware {

class VirtualClock final : public hal::Clock {
 public:
  explicit VirtualClock(hal::TimeNs start_ns = 0) noexcept : now_ns_(start_ns) {}

  // Real-time safe, never blocks.
  hal::TimeNs now() noexcept override { return now_ns_; }
  // Real-time safe, never blocks: sets now() to max(now(), t).
  void sleep_until(hal::TimeNs t) noexcept override {
    if (t > now_ns_) now_ns_ = t;
  }
  // Real-time safe, not thread-safe (loop thread only): time spent computing, in ns.
  void advance(hal::TimeNs dt_ns) noexcept {
    if (dt_ns > 0) now_ns_ += dt_ns;
  }

 private:
  hal::TimeNs now_ns_;
};

}  // namespace llrr::firmware
