// Closed loop: an encoder that jumps (10 deg of joint angle in one sample) mid-exercise.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, EncoderJumpIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"encoder-jump:knee@1.0"};
  const FaultRun r = run_scenario(s);
  expect_fault_handled(r, Expectation{FaultCode::kEncoderJump, 1, 2});
}

}  // namespace
}  // namespace llrr::firmware::fault_test
