#pragma once
// What llrr-rtcheck measures: the control loop's own pacing (CyclePacer) on the monotonic
// clock with an empty cycle, on the loop's own real-time thread (run_realtime_thread), so
// the wake-up latencies are those a session would see on this machine before any work.
#include <cstdint>
#include <string>

#include "firmware/loop/cycle_stats.h"
#include "firmware/loop/realtime_setup.h"
#include "hal/clock.h"

namespace llrr::firmware {

struct RtCheckOptions {
  double rate_hz = 1000.0;
  double duration_s = 10.0;
  int cpu = -1;
  int priority = 80;
  // The board's policy the result is judged against.
  int max_consecutive_overruns = 5;
  double stale_timeout_ms = 3.0;
};

struct RtCheckResult {
  RealtimeReport realtime{};
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         // cycles that overran the next start time
  std::uint64_t missed_periods = 0;   // start times lost in all (a stall through k counts k)
  std::int64_t longest_overrun_run = 0;  // most consecutive overrunning cycles
  DurationHistogram latency{};        // wake-up latency: actual wake - scheduled start
  // The verdict against the policy: no run of max_consecutive_overruns overruns, and the
  // worst wake-up keeps a sample's age (period + latency) within the stale timeout.
  bool pass = false;
  std::string reason;  // why it failed; empty on a pass
};

// Runs on the calling thread; `clock` is the real clock in the tool, a virtual one in tests.
void run_paced_empty_loop(const RtCheckOptions& options, hal::Clock& clock, RtCheckResult& out) noexcept;
// Judges out.latency/overruns against the policy (sets pass and reason).
void judge_rt_check(const RtCheckOptions& options, RtCheckResult& out);

}  // namespace llrr::firmware
