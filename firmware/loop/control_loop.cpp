#include "firmware/loop/control_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace llrr::firmware {

ControlLoop::ControlLoop(const LoopOptions& options, hal::Clock& clock, hal::RobotHardware& hardware,
                         ControlCycle& cycle, TelemetryWriter* telemetry, CycleHook* hook) noexcept
    : options_(options),
      clock_(clock),
      hardware_(hardware),
      cycle_(cycle),
      telemetry_(telemetry),
      hook_(hook),
      period_ns_(static_cast<hal::TimeNs>(std::llround(1e9 / options.rate_hz))) {}

void ControlLoop::count_missed(std::int64_t slots) noexcept {
  stats_.missed_slots += static_cast<std::uint64_t>(slots);
  const std::int64_t run = static_cast<std::int64_t>(stats_.consecutive_overruns) + slots;
  stats_.consecutive_overruns = static_cast<int>(std::min<std::int64_t>(run, INT32_MAX));
  stats_.max_consecutive_overruns = std::max(stats_.max_consecutive_overruns, stats_.consecutive_overruns);
}

bool ControlLoop::run() noexcept {
  const double period_s = static_cast<double>(period_ns_) * 1e-9;
  hal::Feedback fb{};
  hal::Command cmd{};
  TelemetryRecord rec{};
  t0_ns_ = clock_.now();
  CyclePacer pacer(period_ns_);
  window_.configure(options_.overrun_window_cycles);
  std::int64_t overran_before = 0;  // the previous cycle's own overrun, for the window
  pacer.start(t0_ns_);
  hal::TimeNs last_wake = t0_ns_;
  for (std::uint64_t k = 0;; ++k) {
    if (options_.max_cycles != 0 && k >= options_.max_cycles) return false;
    const hal::TimeNs due = pacer.next_ns();
    clock_.sleep_until(due);
    const hal::TimeNs wake = clock_.now();
    const hal::TimeNs wall_start = wall_.now();
    if (k > 0) stats_.period.add(wake - last_wake);
    // Start times that passed before this cycle woke (an oversleep, a stall before it) count
    // now, in the cycle that shows them, each as one missed cycle.
    const std::int64_t late = pacer.late(wake);
    const hal::TimeNs slot = pacer.next_ns();  // the slot this cycle runs in
    if (late > 0) count_missed(late);
    const std::int64_t in_window = window_.add(overran_before + late);
    overran_before = 0;
    stats_.max_missed_in_window = std::max(stats_.max_missed_in_window, in_window);
    // dt from sample times, clamped to a sane range (PX4): a late cycle must not make a
    // derivative or an integrator jump. Counted: the clamp hides time from the estimator.
    const double raw_dt_s = static_cast<double>(wake - last_wake) * 1e-9;
    const double dt_s = k == 0 ? period_s : std::clamp(raw_dt_s, 0.5 * period_s, 2.0 * period_s);
    if (k > 0 && dt_s != raw_dt_s) ++stats_.dt_clamped;
    last_wake = wake;
    const double t_s = static_cast<double>(wake - t0_ns_) * 1e-9;

    if (hook_ != nullptr) hook_->before_cycle(k, t_s);
    if (hardware_.read(wake, fb) == hal::IoStatus::kError) ++io_errors_;
    cycle_.step(t_s, wake, dt_s, stats_.consecutive_overruns, static_cast<int>(std::min<std::int64_t>(in_window, INT32_MAX)),
                fb, cmd, rec);
    if (hardware_.write(wake, slot + period_ns_, cmd) == hal::IoStatus::kError) ++io_errors_;
    const hal::TimeNs wall_compute = wall_.now() - wall_start;
    stats_.compute.add(wall_compute);
    rec.compute_ns = static_cast<std::uint32_t>(std::min<hal::TimeNs>(wall_compute, 0xFFFFFFFF));
    if (hook_ != nullptr) hook_->after_cycle(k);

    ++stats_.cycles;
    const hal::TimeNs end = clock_.now();
    // This cycle's own overrun: a stall through k start times is k missed cycles, seen by the
    // next cycle (the earliest that can react).
    const std::int64_t overran = pacer.finish(end);
    const bool overrun = overran > 0 || late > 0;
    rec.overrun = overrun;
    if (telemetry_ != nullptr) telemetry_->push(rec);
    if (overrun) ++stats_.overruns;
    if (overran > 0) {
      count_missed(overran);
      overran_before = overran;  // into the window with the next cycle's late start
    } else if (late == 0) {
      stats_.consecutive_overruns = 0;
    }
    const bool done = cycle_.done();
    if (hook_ != nullptr) hook_->cycle_done(k);
    if (done) return true;
  }
}

}  // namespace llrr::firmware
