// Closed loop: an encoder whose count stops changing while the knee is being moved.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, FrozenEncoderIsCaughtWithinTwentyCyclesAndLatches) {
  Scenario s;
  s.injections = {"encoder-freeze:knee@1.0"};
  // The acceptance figure (the sim board ships a more lenient 100, see the report).
  s.edit_board = [](BoardConfig& b) { b.limits.frozen_encoder_cycles = 20; };
  s.release = [](hal::PlantHardware& p) { p.freeze_encoder(1, false); };
  const FaultRun r = run_scenario(s);
  // The joint was meant to be moving when the count froze (else there is nothing to detect).
  bool moving = false;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (std::fabs(t.t_s - 1.0) < 1e-9) moving = std::fabs(t.qd_ref_rad_s[1]) > r.limits.frozen_min_ref_speed_rad_s;
  }
  EXPECT_TRUE(moving);
  expect_fault_handled(r, Expectation{FaultCode::kEncoderFrozen, 1, 20});
}

}  // namespace
}  // namespace llrr::firmware::fault_test
