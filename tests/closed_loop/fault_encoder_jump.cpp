// Closed loop: an encoder that jumps (10 deg of joint angle in one sample) mid-exercise.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

// The shipped board has joint sensors: the jump is the motor encoder's, and the knee is held
// with power on its joint sensor (category 2) while hip and ankle stop and hold.
TEST(ClosedLoopFault, EncoderJumpIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"encoder-jump:knee@1.0"};
  const FaultRun r = run_scenario(s);
  // The jump is caught as a jump; the motor-derived angle then stays 10 deg off the joint
  // sensor (the cross-check's mismatch condition, which blocks a reset, stays present), so no
  // reset is accepted until the joints are referenced again.
  Expectation e{FaultCode::kEncoderJump, 1, 2};
  e.reset_stays_refused = true;
  e.controlled_stop = true;
  e.category = StopCategory::k2;
  e.diagnosis = ChannelDiagnosis::kMotorEncoderJump;
  expect_fault_handled(r, e);
}

// Without joint sensors there is no second channel: the jumping joint is cut (category 0).
TEST(ClosedLoopFault, EncoderJumpCutsTheJointOnABoardWithoutJointSensors) {
  Scenario s;
  s.injections = {"encoder-jump:knee@1.0"};
  s.edit_board = [](BoardConfig& b) {
    b.backend.plant.world.clear();
    b.joint_sensors.reset();
    b.encoders.absolute = true;
    b.commissioning = true;
  };
  // The plant's counts are absolute: the jump stays in them, but nothing cross-checks it.
  s.release = [](hal::PlantHardware&) {};
  const FaultRun r = run_scenario(s);
  expect_fault_handled(r, Expectation{FaultCode::kEncoderJump, 1, 2});
}

}  // namespace
}  // namespace llrr::firmware::fault_test
