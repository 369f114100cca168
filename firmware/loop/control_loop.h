#pragma once
// The fixed-rate loop (ros2_control's controller manager, in small): absolute-time pacing on
// a hal::Clock, one read and one write per cycle, overrun detection and counting, cycle-time
// statistics, a telemetry record per cycle. Backend, clock and telemetry are injected, so
// the same loop runs in lockstep with the plant or on the monotonic clock against drives.
#include <cstdint>

#include "firmware/loop/control_cycle.h"
#include "firmware/loop/cycle_pacer.h"
#include "firmware/loop/cycle_stats.h"
#include "firmware/loop/overrun_window.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/telemetry/telemetry_writer.h"
#include "hal/clock.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

// Per-cycle callbacks for the session (fault injection, the patient) and for tests (the
// allocation counter). Both run in the loop thread, inside the cycle: real-time rules apply.
class CycleHook {
 public:
  virtual ~CycleHook() = default;
  // Before the read; t_s is this cycle's loop time.
  virtual void before_cycle(std::uint64_t index, double t_s) noexcept = 0;
  // After the write, before the cycle's end time is taken (so time a hook spends counts as
  // the cycle's compute time: that is how stalls are injected) and the telemetry push.
  virtual void after_cycle(std::uint64_t index) noexcept = 0;
  // Last thing of the cycle, after the overrun check, statistics and telemetry push.
  virtual void cycle_done(std::uint64_t /*index*/) noexcept {}
};

struct LoopOptions {
  double rate_hz = 1000.0;
  std::uint64_t max_cycles = 0;  // safety cap; 0 = none
  int overrun_window_cycles = 1000;  // W of the overrun policy (SafetyLimits)
};

class ControlLoop {
 public:
  // Non-real-time. `telemetry` and `hook` may be null.
  ControlLoop(const LoopOptions& options, hal::Clock& clock, hal::RobotHardware& hardware, ControlCycle& cycle,
              TelemetryWriter* telemetry, CycleHook* hook) noexcept;

  // Runs cycles until the cycle reports done() or max_cycles. Blocks (the real clock) or
  // computes flat out (the virtual one). Returns false when it hit max_cycles.
  bool run() noexcept;

  const CycleStats& stats() const noexcept { return stats_; }
  // Backend read/write failures (kError) seen; the supervisor sees their effect as staleness.
  std::uint64_t io_errors() const noexcept { return io_errors_; }
  hal::TimeNs period_ns() const noexcept { return period_ns_; }
  hal::TimeNs start_ns() const noexcept { return t0_ns_; }

 private:
  void count_missed(std::int64_t slots) noexcept;

  LoopOptions options_;
  hal::Clock& clock_;
  hal::RobotHardware& hardware_;
  ControlCycle& cycle_;
  TelemetryWriter* telemetry_;
  CycleHook* hook_;
  MonotonicClock wall_;  // host time, for compute-time statistics even on the virtual clock
  hal::TimeNs period_ns_;
  hal::TimeNs t0_ns_ = 0;
  CycleStats stats_{};
  OverrunWindow window_{};
  std::uint64_t io_errors_ = 0;
};

}  // namespace llrr::firmware
