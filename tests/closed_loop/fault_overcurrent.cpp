// Closed loop: the current sensor reads 1.5 x the joint's limit mid-exercise.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, OvercurrentIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"overcurrent:ankle@1.0"};
  s.early_reset_after_s = 0.01;  // still reading over the limit: refused
  s.release = [](hal::PlantHardware& p) { p.force_current_reading(2, std::nan("")); };
  const FaultRun r = run_scenario(s);
  Expectation e{FaultCode::kOvercurrent, 2, 2};
  e.reset_blocked_while_present = true;
  expect_fault_handled(r, e);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
