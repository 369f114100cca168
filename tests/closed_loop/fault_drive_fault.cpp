// Closed loop: a drive reports a fault bit (and opens its bridge) mid-exercise.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, DriveFaultBitIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"drive-fault:hip@1.0"};
  // Nothing to end: the drive keeps its sticky bits until re-enabled, which reset() does not
  // do (the next enable sequence does), so reset is accepted with the bits still showing.
  const FaultRun r = run_scenario(s);
  expect_fault_handled(r, Expectation{FaultCode::kDriveFault, 0, 2});
}

}  // namespace
}  // namespace llrr::firmware::fault_test
