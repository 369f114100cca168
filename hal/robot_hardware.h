#pragma once
// The one boundary between the controller and the world (ros2_control style):
// read() once and write() once per cycle, fixed-size data, never blocking past its deadline.
#include "hal/can_bus_report.h"
#include "hal/types.h"

namespace llrr::hal {

class RobotHardware {
 public:
  virtual ~RobotHardware() = default;

  // Non-real-time: opens the bus / builds the plant, checks the drives are present.
  // Returns false with a message in error() when it cannot.
  virtual bool start() = 0;
  // Non-real-time: zero duty, disable every drive, release resources. Idempotent.
  virtual void stop() = 0;

  // Real-time: latest feedback of the three drives as of `now`. Non-blocking; returns
  // kOk when at least one joint has a fresh sample, kNoData when none, kError on a
  // transport failure (details in Feedback::link_errors).
  virtual IoStatus read(TimeNs now, Feedback& out) noexcept = 0;
  // Real-time: sends the cycle's command as one batch. Non-blocking, bounded by deadline.
  virtual IoStatus write(TimeNs now, TimeNs deadline, const Command& cmd) noexcept = 0;

  // Not real-time (after stop()): a CAN backend fills `out` with its bus counters and
  // returns true; a backend without a bus returns false (summary.json `can: null`).
  virtual bool can_report(CanBusReport& out) const noexcept {
    (void)out;
    return false;
  }

  virtual const char* name() const noexcept = 0;
  virtual const char* error() const noexcept = 0;
};

}  // namespace llrr::hal
