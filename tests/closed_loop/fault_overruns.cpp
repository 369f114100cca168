// Closed loop: N cycles in a row overrun their period (each computes 1.5 periods).
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, ConsecutiveOverrunsFaultAtTheNthAndLatch) {
  Scenario s;
  s.injections = {"overruns:5@1.0"};  // the sim board's max_consecutive_overruns is 5
  const FaultRun r = run_scenario(s);
  ASSERT_EQ(r.limits.max_consecutive_overruns, 5);
  // The N-th consecutive overrunning cycle; the loop learns of an overrun at the cycle's end,
  // so the first cycle that can know of N in a row is the next one: the fault must be there.
  const auto& tel = r.result.telemetry;
  std::size_t nth = tel.size();
  int run_len = 0;
  for (std::size_t k = 0; k < tel.size() && nth == tel.size(); ++k) {
    run_len = tel[k].overrun ? run_len + 1 : 0;
    if (run_len == r.limits.max_consecutive_overruns) nth = k;
  }
  ASSERT_LT(nth + 1, tel.size()) << "fewer than N overruns in a row";
  for (std::size_t k = 0; k <= nth; ++k) {
    ASSERT_NE(static_cast<SafetyState>(tel[k].state), SafetyState::kFault) << "before the N-th, k " << k;
  }
  const double t_expected = tel[nth + 1].t_s;
  ASSERT_FALSE(r.result.faults.empty());
  EXPECT_NEAR(r.result.faults.front().t_s, t_expected, 1e-9);
  EXPECT_EQ(r.result.faults.front().value, r.limits.max_consecutive_overruns);
  expect_fault_handled(r, Expectation{FaultCode::kOverruns, -1, 0}, t_expected);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
