#pragma once
// The drive-enable sequence as a polled state machine (one poll per cycle, never blocks):
// ask for the enable bits, then wait until every drive reports status::kEnabled without
// status::kFault; disabling likewise waits until none reports kEnabled. Either side gives
// up after a timeout and says which drive did not follow.
#include <cstdint>

#include "hal/types.h"

namespace llrr::firmware {

class DriveEnableSequencer {
 public:
  enum class Phase : std::uint8_t { kDisabled, kEnabling, kEnabled, kDisabling };

  struct Poll {
    bool enable = false;        // enable bits to send this cycle
    bool became_enabled = false;  // every drive reports enabled, first cycle
    bool timed_out = false;     // the drive `joint` did not follow within the timeout
    std::int8_t joint = -1;
    std::uint16_t status = 0;   // that drive's status bits, for the fault record
  };

  // Non-real-time.
  void set_timeout(hal::TimeNs timeout_ns) noexcept { timeout_ns_ = timeout_ns; }

  // Real-time. The timer starts at the next poll.
  void request_enable() noexcept { begin(Phase::kEnabling); }
  void request_disable() noexcept {
    if (phase_ != Phase::kDisabled) begin(Phase::kDisabling);
  }

  // Real-time, once per cycle. `fb` may be null (no feedback yet: nothing can be confirmed).
  Poll poll(hal::TimeNs now_ns, const hal::Feedback* fb) noexcept;

  Phase phase() const noexcept { return phase_; }
  bool commanded_enabled() const noexcept {
    return phase_ == Phase::kEnabling || phase_ == Phase::kEnabled;
  }

 private:
  void begin(Phase p) noexcept {
    phase_ = p;
    timer_pending_ = true;
  }

  Phase phase_ = Phase::kDisabled;
  bool timer_pending_ = false;
  hal::TimeNs started_ns_ = 0;
  hal::TimeNs timeout_ns_ = 200'000'000;
};

}  // namespace llrr::firmware
