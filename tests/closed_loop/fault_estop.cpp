// Closed loop: the e-stop is pressed mid-exercise (drive power cut), later released.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, EstopIsCaughtWithinTwoCyclesAndLatchesUntilResetAfterRelease) {
  Scenario s;
  s.injections = {"estop@1.0"};
  s.early_reset_after_s = 0.01;  // still pressed: refused
  s.release = [](hal::PlantHardware& p) { p.set_estop(false); };
  const FaultRun r = run_scenario(s);
  Expectation e{FaultCode::kEstop, -1, 2};
  e.reset_blocked_while_present = true;
  expect_fault_handled(r, e);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
