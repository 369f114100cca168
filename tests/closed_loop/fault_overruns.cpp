// Closed loop: the overrun policy. N missed start times in a row, or M within the last W
// cycles, is a fault; a stall through k start times counts k.
#include <cmath>

#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, ConsecutiveOverrunsFaultAtTheNthAndLatch) {
  Scenario s;
  s.injections = {"overruns:5@1.0"};  // the sim board's max_consecutive_overruns is 5
  const FaultRun r = run_scenario(s);
  ASSERT_EQ(r.limits.max_consecutive_overruns, 5);
  // What is counted is missed start times: the grid times t0 + k T that passed, strictly,
  // while a cycle of the run still ran (the next cycle runs in the latest of them). In virtual
  // time a cycle wakes when the one before ended, so by the cycle that wakes at w the run that
  // began with the cycle due at 1.000 s has missed the grid times strictly inside (1.000, w):
  // the fault belongs to the first cycle with w - 1.000 > N T. (Five cycles of 1.5 T each
  // fall 2.5 T behind: they miss 7 start times, the 5th already in the 5th cycle's wake.)
  const auto& tel = r.result.telemetry;
  const double period = r.period_s;
  const int n = r.limits.max_consecutive_overruns;
  std::size_t expected = tel.size();
  for (std::size_t k = 0; k < tel.size() && expected == tel.size(); ++k) {
    if (tel[k].t_s - 1.0 > n * period + 1e-9) expected = k;
  }
  ASSERT_LT(expected, tel.size());
  for (std::size_t k = 0; k < expected; ++k) {
    ASSERT_NE(static_cast<SafetyState>(tel[k].state), SafetyState::kFault) << "before the N-th, k " << k;
  }
  const double t_expected = tel[expected].t_s;
  ASSERT_FALSE(r.result.faults.empty());
  EXPECT_NEAR(r.result.faults.front().t_s, t_expected, 1e-9);
  EXPECT_EQ(r.result.faults.front().value, std::ceil((t_expected - 1.0) / period - 1e-9) - 1.0);
  EXPECT_GE(r.result.faults.front().value, n);
  expect_fault_handled(r, Expectation{FaultCode::kOverruns, -1, 0}, t_expected);
}

// One stall through ~100 periods (a preempted loop: the case of a --realtime gait on a loaded
// machine) is ~100 missed cycles, not one overrun: the overrun fault comes in the first cycle
// after it, first in the record, before the jumps and limit breaches the stall causes.
TEST(ClosedLoopFault, ALongStallCountsEveryMissedCycleAndIsTheRecordedCause) {
  Scenario s;
  s.injections = {"stall:100@2.0"};
  const FaultRun r = run_scenario(s);
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  const SessionFault& f = r.result.faults.front();
  EXPECT_EQ(f.code, FaultCode::kOverruns) << fault_name(f.code);
  EXPECT_GE(f.value, 99.0);  // the stall's start times, every one a missed cycle
  EXPECT_LE(f.value, 101.0);
  // The cycle after the stalled one: 2.0 s plus the stall.
  EXPECT_NEAR(f.t_s, 2.0 + 0.1 + 0.001, 0.0015);
  EXPECT_GE(r.result.timing.missed_slots, 99u);
}

// Isolated overruns, never two in a row, fault once M of them fall within W cycles (the sim
// board: 10 in 1000): a loop that keeps missing its slot is not keeping time.
TEST(ClosedLoopFault, IsolatedOverrunsFaultWhenTheWindowFills) {
  Scenario s;
  for (int k = 0; k < 10; ++k) s.injections.push_back("overruns:1@" + std::to_string(1.0 + 0.05 * k));
  const FaultRun r = run_scenario(s);
  ASSERT_EQ(r.limits.max_overruns_in_window, 10);
  ASSERT_EQ(r.limits.overrun_window_cycles, 1000);
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  const SessionFault& f = r.result.faults.front();
  EXPECT_EQ(f.code, FaultCode::kOverruns) << fault_name(f.code);
  EXPECT_EQ(f.value, -10.0);  // the window's rule (negative), 10 missed
  // In the cycle after the 10th overrun (the one at 1.45 s).
  EXPECT_NEAR(f.t_s, 1.45 + 0.001, 0.0015);
  EXPECT_EQ(r.result.timing.max_consecutive_overruns, 1);
  // Nine, spread the same way, are no fault.
  Scenario nine;
  for (int k = 0; k < 9; ++k) nine.injections.push_back("overruns:1@" + std::to_string(1.0 + 0.05 * k));
  const FaultRun ok = run_scenario(nine);
  EXPECT_EQ(ok.result.end, SessionEnd::kCompleted) << ok.result.reason;
}

}  // namespace
}  // namespace llrr::firmware::fault_test
