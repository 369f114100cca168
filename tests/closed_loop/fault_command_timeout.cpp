// Closed loop: a stalled loop (--inject stall:MS@T) meets the drives' command watchdog in
// simulation as on the robot (hal/can_protocol/PROTOCOL.md): no command for
// backend.plant.command_timeout_ms (5 ms) and every enabled drive latches
// fault_command_timeout and brakes, during the stall, before the loop is back to see it.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

struct StallRun {
  FaultRun run;
  const TelemetryRecord* after = nullptr;  // the first record after the stall
};

StallRun stall(double timeout_s) {
  Scenario s;
  s.injections = {"stall:20@2.0"};
  s.edit_board = [timeout_s](BoardConfig& b) { b.backend.plant.command_timeout_s = timeout_s; };
  StallRun r{run_scenario(s), nullptr};
  for (const TelemetryRecord& t : r.run.result.telemetry) {
    if (t.t_s > 2.0 + 0.02 - 1e-9) {
      r.after = &t;
      break;
    }
  }
  return r;
}

TEST(ClosedLoopFault, AStalledLoopMeetsTheDrivesCommandWatchdog) {
  const StallRun w = stall(0.005);
  ASSERT_EQ(w.run.result.end, SessionEnd::kFault) << w.run.result.reason;
  ASSERT_NE(w.after, nullptr);
  // The loop's own verdict on the stall stays the recorded cause ...
  EXPECT_EQ(w.run.result.faults.front().code, FaultCode::kOverruns) << fault_name(w.run.result.faults.front().code);
  // ... and the drives had already latched their watchdog: every drive reports it in the first
  // feedback after the stall, and the supervisor records it as a drive fault.
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NE(w.after->drive_faults[j] & hal::drive_fault::kCommandTimeout, 0u) << hal::kJointNames[j];
    EXPECT_EQ(w.after->drive_status[j] & hal::status::kEnabled, 0u) << hal::kJointNames[j];
  }
  bool drive_fault = false;
  for (const SessionFault& f : w.run.result.faults) {
    drive_fault = drive_fault || (f.code == FaultCode::kDriveFault &&
                                  (static_cast<std::uint32_t>(f.value) & hal::drive_fault::kCommandTimeout) != 0);
  }
  EXPECT_TRUE(drive_fault);
  expect_never_past_hard_limits(w.run);

  // Without the watchdog (command_timeout_ms 0) the drives run on the stale command through the
  // stall: no drive fault, the bridges on until the loop's fault opens them.
  const StallRun o = stall(0.0);
  ASSERT_NE(o.after, nullptr);
  EXPECT_EQ(o.run.result.faults.front().code, FaultCode::kOverruns);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(o.after->drive_faults[j], 0u) << hal::kJointNames[j];
  for (const SessionFault& f : o.run.result.faults) EXPECT_NE(f.code, FaultCode::kDriveFault);
}

// A stall shorter than the watchdog: the drives keep the last command, nothing latches.
TEST(ClosedLoopFault, AStallShorterThanTheWatchdogLeavesTheDrivesOn) {
  Scenario s;
  s.injections = {"stall:3@2.0"};
  const FaultRun r = run_scenario(s);
  for (const SessionFault& f : r.result.faults) EXPECT_NE(f.code, FaultCode::kDriveFault) << r.result.reason;
  for (const TelemetryRecord& t : r.result.telemetry) {
    for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(t.drive_faults[j] & hal::drive_fault::kCommandTimeout, 0u) << t.t_s;
  }
}

}  // namespace
}  // namespace llrr::firmware::fault_test
