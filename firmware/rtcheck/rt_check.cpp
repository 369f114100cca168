#include "firmware/rtcheck/rt_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "firmware/loop/cycle_pacer.h"

namespace llrr::firmware {

void run_paced_empty_loop(const RtCheckOptions& options, hal::Clock& clock, RtCheckResult& out) noexcept {
  const hal::TimeNs period_ns = static_cast<hal::TimeNs>(std::llround(1e9 / options.rate_hz));
  const auto cycles = static_cast<std::uint64_t>(std::llround(options.duration_s * options.rate_hz));
  CyclePacer pacer(period_ns);
  pacer.start(clock.now() + period_ns);
  std::int64_t run = 0;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const hal::TimeNs due = pacer.next_ns();
    clock.sleep_until(due);
    const hal::TimeNs wake = clock.now();
    out.latency.add(std::max<hal::TimeNs>(0, wake - due));
    // The empty cycle: it ends when it wakes. Overrunning is waking after the next start.
    const std::int64_t missed = pacer.finish(clock.now());
    ++out.cycles;
    if (missed > 0) {
      ++out.overruns;
      out.missed_periods += static_cast<std::uint64_t>(missed);
      ++run;
      out.longest_overrun_run = std::max(out.longest_overrun_run, run);
    } else {
      run = 0;
    }
  }
}

void judge_rt_check(const RtCheckOptions& options, RtCheckResult& out) {
  const double period_ms = 1e3 / options.rate_hz;
  const double worst_age_ms = period_ms + static_cast<double>(out.latency.max()) * 1e-6;
  char buf[256];
  if (out.longest_overrun_run >= options.max_consecutive_overruns) {
    std::snprintf(buf, sizeof buf, "%lld consecutive overruns, the board faults at %d",
                  static_cast<long long>(out.longest_overrun_run), options.max_consecutive_overruns);
    out.pass = false;
    out.reason = buf;
  } else if (worst_age_ms > options.stale_timeout_ms) {
    std::snprintf(buf, sizeof buf,
                  "worst wake-up %.3f ms late: a sample would be %.3f ms old, the stale timeout is %.3f ms",
                  static_cast<double>(out.latency.max()) * 1e-6, worst_age_ms, options.stale_timeout_ms);
    out.pass = false;
    out.reason = buf;
  } else {
    out.pass = true;
    out.reason.clear();
  }
}

}  // namespace llrr::firmware
