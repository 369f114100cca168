// Closed loop: an encoder that jumps (10 deg of joint angle in one sample) mid-exercise.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, EncoderJumpIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"encoder-jump:knee@1.0"};
  const FaultRun r = run_scenario(s);
  // The jump is caught as a jump; the motor-derived angle then stays 10 deg off the joint
  // sensor (the cross-check's mismatch condition, which blocks a reset, stays present), so no
  // reset is accepted until the joints are referenced again.
  Expectation e{FaultCode::kEncoderJump, 1, 2};
  e.reset_stays_refused = true;
  expect_fault_handled(r, e);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
